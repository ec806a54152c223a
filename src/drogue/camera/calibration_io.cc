#include "drogue/camera/calibration_io.h"

#include <cmath>

#include <opencv2/core/persistence.hpp>

#include "drogue/util/error.h"
#include "drogue/util/file.h"

namespace drogue {
namespace {

// The matrix under `key`, which must be rows x cols (a distortion vector may be stored as a
// row or as a column).
cv::Mat ReadMatrix(const cv::FileStorage& fs, const std::string& path, const std::string& key,
                   int rows, int cols) {
  cv::Mat m = ReadStorageMatrix(fs, path, key);
  if (rows == 1 && m.cols == 1) m = m.t();
  CheckInput(m.rows == rows && m.cols == cols,
             path + ": key " + key + " must be " + std::to_string(rows) + "x" +
                 std::to_string(cols) + ", found " + std::to_string(m.rows) + "x" +
                 std::to_string(m.cols));
  return m;
}

int ReadInt(const cv::FileStorage& fs, const std::string& path, const std::string& key) {
  const cv::FileNode node = fs[key];
  CheckInput(!node.empty(), path + ": missing key " + key);
  CheckInput(node.isInt(), path + ": key " + key + " must be an integer");
  return static_cast<int>(node);
}

}  // namespace

cv::Mat ReadStorageMatrix(const cv::FileStorage& fs, const std::string& path,
                          const std::string& key) {
  const cv::FileNode node = fs[key];
  CheckInput(!node.empty(), path + ": missing key " + key);
  cv::Mat m;
  try {
    node >> m;
  } catch (const cv::Exception&) {
    throw InputError(path + ": key " + key + " is not a matrix");
  }
  CheckInput(!m.empty() && m.channels() == 1, path + ": key " + key + " is not a matrix");
  m.convertTo(m, CV_64F);
  for (int i = 0; i < static_cast<int>(m.total()); ++i) {
    CheckInput(std::isfinite(m.at<double>(i)), path + ": key " + key + " has a non-finite value");
  }
  return m;
}

cv::FileStorage OpenCalibrationStorage(const std::string& path) {
  // Checked first: OpenCV would log its own line about a missing file, and block on a FIFO.
  CheckRegularFile(path, "calibration file");
  cv::FileStorage fs;
  try {
    fs.open(path, cv::FileStorage::READ);
  } catch (const cv::Exception&) {
    throw InputError(path + ": not a readable OpenCV YAML/XML calibration file");
  }
  CheckInput(fs.isOpened(), path + ": cannot open calibration file");
  return fs;
}

StereoRig ReadStereoRig(const std::string& path) {
  const cv::FileStorage fs = OpenCalibrationStorage(path);
  StereoRig rig;
  rig.image_size.width = ReadInt(fs, path, "image_width");
  rig.image_size.height = ReadInt(fs, path, "image_height");
  rig.K1 = cv::Matx33d(ReadMatrix(fs, path, "K1", 3, 3));
  rig.D1 = cv::Vec<double, 5>(ReadMatrix(fs, path, "D1", 1, 5));
  rig.K2 = cv::Matx33d(ReadMatrix(fs, path, "K2", 3, 3));
  rig.D2 = cv::Vec<double, 5>(ReadMatrix(fs, path, "D2", 1, 5));
  rig.R = cv::Matx33d(ReadMatrix(fs, path, "R", 3, 3));
  rig.T_mm = cv::Vec3d(ReadMatrix(fs, path, "T", 3, 1));
  try {
    rig.Check();
  } catch (const InputError& e) {
    throw InputError(path + ": " + e.what());
  }
  return rig;
}

void WriteStereoRig(const StereoRig& rig, const std::string& path) {
  cv::FileStorage fs;
  try {
    fs.open(path, cv::FileStorage::WRITE);
  } catch (const cv::Exception&) {
    throw InputError(path + ": cannot write calibration file");
  }
  CheckInput(fs.isOpened(), path + ": cannot write calibration file");
  fs << "image_width" << rig.image_size.width;
  fs << "image_height" << rig.image_size.height;
  fs << "K1" << cv::Mat(rig.K1) << "D1" << cv::Mat(rig.D1).t();
  fs << "K2" << cv::Mat(rig.K2) << "D2" << cv::Mat(rig.D2).t();
  fs << "R" << cv::Mat(rig.R) << "T" << cv::Mat(rig.T_mm);
}

void CheckImageSize(const StereoRig& rig, cv::Size image_size, const std::string& what) {
  CheckInput(image_size == rig.image_size,
             what + ": image is " + std::to_string(image_size.width) + "x" +
                 std::to_string(image_size.height) + " but the calibration is for " +
                 std::to_string(rig.image_size.width) + "x" +
                 std::to_string(rig.image_size.height));
}

}  // namespace drogue
