#include "drogue/camera/calibration_import.h"

#include <cctype>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/core/persistence.hpp>

#include "drogue/camera/calibration_io.h"
#include "drogue/util/error.h"
#include "drogue/util/file.h"
#include "drogue/util/parse_number.h"

namespace drogue {
namespace {

std::string ReadText(const std::string& path) {
  CheckRegularFile(path, "calibration file");
  std::ifstream in(path, std::ios::binary);
  CheckInput(in.good(), path + ": cannot open calibration file");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string Trim(const std::string& s) {
  const auto begin = s.find_first_not_of(" \t\r\n");
  if (begin == std::string::npos) return "";
  const auto end = s.find_last_not_of(" \t\r\n");
  return s.substr(begin, end - begin + 1);
}

bool LooksLikeFileStorage(const std::string& text) {
  const std::string head = Trim(text.substr(0, 64));
  return head.rfind("%YAML", 0) == 0 || head.rfind("<", 0) == 0 || head.rfind("{", 0) == 0;
}

std::string SizeText(cv::Size size) {
  return std::to_string(size.width) + "x" + std::to_string(size.height);
}

// The image size from the option and/or the file; both given must agree.
cv::Size ResolveImageSize(std::optional<cv::Size> from_option, std::optional<cv::Size> from_file,
                          const std::string& path, const std::string& keys) {
  CheckInput(from_option || from_file,
             path + ": the file has no image size (" + keys + "); give it (--image-size WxH)");
  CheckInput(!from_option || !from_file || *from_option == *from_file,
             path + ": the given image size " + (from_option ? SizeText(*from_option) : "") +
                 " differs from the file's " + (from_file ? SizeText(*from_file) : ""));
  return from_option ? *from_option : *from_file;
}

void CheckFocalLengths(const cv::Matx33d& K, const std::string& where) {
  CheckInput(K(0, 0) > 0 && K(1, 1) > 0, where + " has a non-positive focal length");
}

StereoRig CheckedRig(const StereoRig& rig, const std::string& path) {
  try {
    rig.Check();
  } catch (const InputError& e) {
    throw InputError(path + ": " + e.what());
  }
  return rig;
}

// --- OpenCV stereo_calib sample ---

std::string ShapeText(const cv::Mat& m) {
  return std::to_string(m.rows) + "x" + std::to_string(m.cols);
}

cv::Matx33d ReadStorage3x3(const cv::FileStorage& fs, const std::string& path,
                           const std::string& key) {
  const cv::Mat m = ReadStorageMatrix(fs, path, key);
  CheckInput(m.rows == 3 && m.cols == 3,
             path + ": key " + key + " must be 3x3, found " + ShapeText(m));
  return cv::Matx33d(m);
}

cv::Vec<double, 5> ReadStorageDistortion(const cv::FileStorage& fs, const std::string& path,
                                         const std::string& key) {
  const cv::Mat m = ReadStorageMatrix(fs, path, key);
  const int n = static_cast<int>(m.total());
  CheckInput((m.rows == 1 || m.cols == 1) && (n == 4 || n == 5 || n == 8 || n == 12 || n == 14),
             path + ": key " + key + " must be a vector of 4, 5, 8, 12 or 14 coefficients, found " +
                 ShapeText(m));
  cv::Vec<double, 5> d = {};
  for (int i = 0; i < n; ++i) {
    if (i < 5) {
      d[i] = m.at<double>(i);
    } else {
      CheckInput(m.at<double>(i) == 0,
                 path + ": key " + key + " has a non-zero coefficient " + std::to_string(i + 1) +
                     " (rational/thin-prism/tilt model); drogue's lens model is k1 k2 p1 p2 k3 "
                     "(recalibrate without CALIB_RATIONAL_MODEL)");
    }
  }
  return d;
}

std::optional<cv::Size> ReadStorageImageSize(const cv::FileStorage& fs, const std::string& path) {
  const cv::FileNode w = fs["image_width"];
  const cv::FileNode h = fs["image_height"];
  if (w.empty() && h.empty()) return std::nullopt;
  CheckInput(w.isInt() && h.isInt(),
             path + ": image_width and image_height must both be present and integers");
  return cv::Size(static_cast<int>(w), static_cast<int>(h));
}

// --- Bouguet Calib_Results_stereo.m ---

// The `name = value` statements of a MATLAB script, comments removed: the value texts by
// name, in the order assigned. Statements end at ';', ',' or a line end outside brackets;
// statements that are not a plain assignment are skipped.
std::map<std::string, std::vector<std::string>> ReadMatlabAssignments(const std::string& path) {
  std::string text;
  {
    std::istringstream lines(ReadText(path));
    for (std::string line; std::getline(lines, line);) {
      text += line.substr(0, line.find('%')) + "\n";
    }
  }
  std::vector<std::string> statements(1);
  int depth = 0;
  for (const char c : text) {
    if (c == '[') ++depth;
    if (c == ']' && depth > 0) --depth;
    if (depth == 0 && (c == ';' || c == ',' || c == '\n')) {
      statements.emplace_back();
    } else {
      statements.back() += c == '\n' ? ';' : c;  // a line end inside brackets ends a row
    }
  }
  std::map<std::string, std::vector<std::string>> values;
  for (const std::string& statement : statements) {
    const auto eq = statement.find('=');
    if (eq == std::string::npos || statement.compare(eq, 2, "==") == 0) continue;
    const std::string name = Trim(statement.substr(0, eq));
    const bool is_identifier =
        !name.empty() && std::isalpha(static_cast<unsigned char>(name[0])) &&
        name.find_first_not_of(
            "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_") == std::string::npos;
    if (is_identifier) values[name].push_back(Trim(statement.substr(eq + 1)));
  }
  return values;
}

// The numbers of variable `name`, assigned once: a scalar or a bracketed vector (separators
// ; , blanks), each a decimal number (ParseDouble).
std::vector<double> MatlabNumbers(const std::map<std::string, std::vector<std::string>>& values,
                                  const std::string& path, const std::string& name,
                                  size_t count) {
  const auto it = values.find(name);
  CheckInput(it != values.end(), path + ": missing variable " + name);
  CheckInput(it->second.size() == 1, path + ": variable " + name + " is assigned " +
                                         std::to_string(it->second.size()) + " times");
  std::string text = it->second.front();
  if (!text.empty() && text.back() == '\'') text.pop_back();  // a transposed vector
  text = Trim(text);
  const std::string ill_formed = path + ": variable " + name + " is not a numeric " +
                                 (count == 1 ? "scalar" : "vector");
  if (!text.empty() && text.front() == '[') {
    CheckInput(text.back() == ']', ill_formed);
    text = text.substr(1, text.size() - 2);
  }
  for (char& c : text) {
    if (c == ';' || c == ',') c = ' ';
  }
  std::vector<double> numbers;
  std::istringstream tokens(text);
  for (std::string token; tokens >> token;) {
    numbers.push_back(ParseDouble(token, path + ": variable " + name));
  }
  CheckInput(numbers.size() == count, path + ": variable " + name + " must have " +
                                          std::to_string(count) + " values, found " +
                                          std::to_string(numbers.size()));
  return numbers;
}

void ReadBouguetCamera(const std::map<std::string, std::vector<std::string>>& values, const std::string& path,
                       const std::string& side, cv::Matx33d& K, cv::Vec<double, 5>& D) {
  const auto fc = MatlabNumbers(values, path, "fc_" + side, 2);
  const auto cc = MatlabNumbers(values, path, "cc_" + side, 2);
  const auto kc = MatlabNumbers(values, path, "kc_" + side, 5);
  const double alpha_c =
      values.count("alpha_c_" + side) ? MatlabNumbers(values, path, "alpha_c_" + side, 1)[0] : 0.0;
  K = cv::Matx33d(fc[0], alpha_c * fc[0], cc[0], 0, fc[1], cc[1], 0, 0, 1);
  CheckFocalLengths(K, path + ": variable fc_" + side);
  D = cv::Vec<double, 5>(kc[0], kc[1], kc[2], kc[3], kc[4]);
}

}  // namespace

std::string CalibrationFormatName(CalibrationFormat format) {
  switch (format) {
    case CalibrationFormat::kCanonical:
      return "canonical";
    case CalibrationFormat::kOpenCvSample:
      return "opencv-stereo-calib";
    case CalibrationFormat::kBouguet:
      return "bouguet-matlab";
  }
  return "unknown";
}

CalibrationFormat DetectCalibrationFormat(const std::string& path) {
  const std::string text = ReadText(path);
  if (!LooksLikeFileStorage(text) && text.find("fc_left") != std::string::npos) {
    return CalibrationFormat::kBouguet;
  }
  CheckInput(LooksLikeFileStorage(text),
             path + ": not a recognized calibration file (expected the canonical YAML, OpenCV "
                    "stereo_calib's intrinsics.yml or Bouguet's Calib_Results_stereo.m)");
  const cv::FileStorage fs = OpenFileStorage(path, "calibration");
  if (!fs["K1"].empty()) return CalibrationFormat::kCanonical;
  if (!fs["M1"].empty()) return CalibrationFormat::kOpenCvSample;
  throw InputError(path + ": has neither key K1 (canonical calibration) nor M1 (OpenCV "
                          "stereo_calib intrinsics)");
}

StereoRig ImportOpenCvStereoCalib(const std::string& intrinsics_path,
                                  const std::string& extrinsics_path,
                                  std::optional<cv::Size> image_size) {
  const cv::FileStorage intrinsics = OpenFileStorage(intrinsics_path, "calibration");
  const std::string& rt_path = extrinsics_path.empty() ? intrinsics_path : extrinsics_path;
  const cv::FileStorage extrinsics = OpenFileStorage(rt_path, "calibration");
  StereoRig rig;
  rig.K1 = ReadStorage3x3(intrinsics, intrinsics_path, "M1");
  CheckFocalLengths(rig.K1, intrinsics_path + ": key M1");
  rig.D1 = ReadStorageDistortion(intrinsics, intrinsics_path, "D1");
  rig.K2 = ReadStorage3x3(intrinsics, intrinsics_path, "M2");
  CheckFocalLengths(rig.K2, intrinsics_path + ": key M2");
  rig.D2 = ReadStorageDistortion(intrinsics, intrinsics_path, "D2");
  rig.R = ReadStorage3x3(extrinsics, rt_path, "R");
  const cv::Mat T = ReadStorageMatrix(extrinsics, rt_path, "T");
  CheckInput(T.total() == 3 && (T.rows == 1 || T.cols == 1),
             rt_path + ": key T must be 3x1, found " + ShapeText(T));
  rig.T_mm = cv::Vec3d(T.at<double>(0), T.at<double>(1), T.at<double>(2));
  std::optional<cv::Size> size_in_file = ReadStorageImageSize(intrinsics, intrinsics_path);
  if (!size_in_file) size_in_file = ReadStorageImageSize(extrinsics, rt_path);
  rig.image_size =
      ResolveImageSize(image_size, size_in_file, intrinsics_path, "no image_width, image_height");
  return CheckedRig(rig, intrinsics_path);
}

StereoRig ImportBouguetStereo(const std::string& path, std::optional<cv::Size> image_size) {
  const auto values = ReadMatlabAssignments(path);
  StereoRig rig;
  ReadBouguetCamera(values, path, "left", rig.K1, rig.D1);
  ReadBouguetCamera(values, path, "right", rig.K2, rig.D2);
  const auto om = MatlabNumbers(values, path, "om", 3);
  cv::Rodrigues(cv::Vec3d(om[0], om[1], om[2]), rig.R);
  const auto T = MatlabNumbers(values, path, "T", 3);
  rig.T_mm = cv::Vec3d(T[0], T[1], T[2]);
  std::optional<cv::Size> size_in_file;
  if (values.count("nx") || values.count("ny")) {
    const double nx = MatlabNumbers(values, path, "nx", 1)[0];
    const double ny = MatlabNumbers(values, path, "ny", 1)[0];
    CheckInput(nx >= 1 && ny >= 1 && nx <= kMaxImageSidePx && ny <= kMaxImageSidePx &&
                   nx == std::floor(nx) && ny == std::floor(ny),
               path + ": variables nx, ny must be integers in 1.." +
                   std::to_string(kMaxImageSidePx));
    size_in_file = cv::Size(static_cast<int>(nx), static_cast<int>(ny));
  }
  rig.image_size = ResolveImageSize(image_size, size_in_file, path, "no nx, ny");
  return CheckedRig(rig, path);
}

StereoRig LoadAnyCalibration(const std::string& path, const std::string& extrinsics_path,
                             std::optional<cv::Size> image_size) {
  switch (DetectCalibrationFormat(path)) {
    case CalibrationFormat::kCanonical: {
      const StereoRig rig = ReadStereoRig(path);
      if (image_size) CheckImageSize(rig, *image_size, path + ": the given image size");
      return rig;
    }
    case CalibrationFormat::kOpenCvSample:
      return ImportOpenCvStereoCalib(path, extrinsics_path, image_size);
    case CalibrationFormat::kBouguet:
      return ImportBouguetStereo(path, image_size);
  }
  throw InputError(path + ": unknown calibration format");
}

cv::Size ParseImageSize(const std::string& text, const std::string& what) {
  int width = 0;
  int height = 0;
  char x = 0;
  std::istringstream in(text);
  const bool parsed = static_cast<bool>(in >> width >> x >> height) && (x == 'x' || x == 'X') &&
                      (in >> std::ws).eof();
  CheckInput(parsed && width > 0 && height > 0,
             what + ": expected two positive integers as AxB (e.g. 1936x1456, 9x6), got '" +
                 text + "'");
  return cv::Size(width, height);
}

}  // namespace drogue
