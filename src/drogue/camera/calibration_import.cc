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
#include "drogue/camera/plain_yaml.h"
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

// --- ROS camera_info and Kalibr camchain (plain YAML) ---

constexpr double kMmPerMetre = 1000;
// How far from orthonormal a rectification rotation may be (|R^T R - I|, Frobenius).
constexpr double kRotationTolerance = 1e-6;

// An image side in 1..kMaxImageSidePx.
int YamlSide(const YamlNode& node, const std::string& path) {
  return static_cast<int>(YamlInt(node, path, 1, kMaxImageSidePx));
}

// The {rows, cols, data} matrix `key` of a camera_info file, which must be rows x cols.
cv::Mat RosMatrix(const YamlNode& root, const std::string& path, const std::string& key, int rows,
                  int cols) {
  const YamlNode& node = YamlField(root, key, path);
  const long long found_rows = YamlInt(YamlField(node, "rows", path), path, 0, 1000);
  const long long found_cols = YamlInt(YamlField(node, "cols", path), path, 0, 1000);
  CheckInput(found_rows == rows && found_cols == cols,
             path + ": key " + key + " must be " + std::to_string(rows) + "x" +
                 std::to_string(cols) + ", found " + std::to_string(found_rows) + "x" +
                 std::to_string(found_cols));
  const std::vector<double> data =
      YamlNumbers(YamlField(node, "data", path), path, static_cast<std::size_t>(rows * cols));
  return cv::Mat(data, true).reshape(1, rows);
}

void CheckDistortionModel(const std::string& model, const std::string& expected,
                          const std::string& where) {
  CheckInput(model == expected, where + " is '" + model + "'; drogue reads only '" + expected +
                                    "' (OpenCV's k1 k2 p1 p2 k3 lens model)");
}

struct RosCamera {
  cv::Size image_size;
  cv::Matx33d K;
  cv::Vec<double, 5> D;
  cv::Matx33d rectification;  // camera frame -> rectified frame
  cv::Vec3d t_m;              // rectified frame -> this rectified camera, metres
};

RosCamera ReadRosCamera(const std::string& path) {
  const YamlNode root = ReadPlainYaml(path);
  RosCamera camera;
  camera.image_size = cv::Size(YamlSide(YamlField(root, "image_width", path), path),
                               YamlSide(YamlField(root, "image_height", path), path));
  camera.K = cv::Matx33d(RosMatrix(root, path, "camera_matrix", 3, 3));
  CheckFocalLengths(camera.K, path + ": key camera_matrix");
  CheckDistortionModel(YamlString(YamlField(root, "distortion_model", path), path), "plumb_bob",
                       path + ": key distortion_model");
  camera.D = cv::Vec<double, 5>(RosMatrix(root, path, "distortion_coefficients", 1, 5));
  camera.rectification = cv::Matx33d(RosMatrix(root, path, "rectification_matrix", 3, 3));
  CheckInput(cv::norm(camera.rectification.t() * camera.rectification - cv::Matx33d::eye()) <=
                     kRotationTolerance &&
                 cv::determinant(camera.rectification) > 0,
             path + ": key rectification_matrix is not a rotation");
  const cv::Matx34d P(RosMatrix(root, path, "projection_matrix", 3, 4));
  const cv::Matx33d K_rectified = P.get_minor<3, 3>(0, 0);
  CheckInput(K_rectified(0, 0) > 0 && K_rectified(1, 1) > 0 &&
                 K_rectified(2, 0) == 0 && K_rectified(2, 1) == 0 && K_rectified(2, 2) == 1,
             path + ": key projection_matrix is not [fx' 0 cx' Tx; 0 fy' cy' Ty; 0 0 1 0]");
  camera.t_m = K_rectified.inv() * cv::Vec3d(P(0, 3), P(1, 3), P(2, 3));
  return camera;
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
    case CalibrationFormat::kRosCameraInfo:
      return "ros-camera-info";
    case CalibrationFormat::kKalibr:
      return "kalibr";
  }
  return "unknown";
}

CalibrationFormat DetectCalibrationFormat(const std::string& path) {
  const std::string text = ReadText(path);
  if (!LooksLikeFileStorage(text) && text.find("fc_left") != std::string::npos) {
    return CalibrationFormat::kBouguet;
  }
  if (!LooksLikeFileStorage(text)) {
    const YamlNode root = ReadPlainYaml(path);
    if (root.Find("camera_matrix")) return CalibrationFormat::kRosCameraInfo;
    if (root.Find("cam0")) return CalibrationFormat::kKalibr;
    throw InputError(path + ": not a recognized calibration file (expected the canonical YAML, "
                            "OpenCV stereo_calib's intrinsics.yml, Bouguet's "
                            "Calib_Results_stereo.m, a ROS camera_info or a Kalibr camchain)");
  }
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

StereoRig ImportRosStereo(const std::string& left_path, const std::string& right_path) {
  const RosCamera left = ReadRosCamera(left_path);
  const RosCamera right = ReadRosCamera(right_path);
  CheckInput(left.image_size == right.image_size,
             right_path + ": image size " + SizeText(right.image_size) + " differs from " +
                 left_path + "'s " + SizeText(left.image_size));
  StereoRig rig;
  rig.image_size = left.image_size;
  rig.K1 = left.K;
  rig.D1 = left.D;
  rig.K2 = right.K;
  rig.D2 = right.D;
  rig.R = right.rectification.t() * left.rectification;
  rig.T_mm = kMmPerMetre * (right.rectification.t() * (right.t_m - left.t_m));
  CheckInput(cv::norm(rig.T_mm) > 0,
             right_path + ": key projection_matrix has no baseline (P(0,3) = -fx' * baseline "
                          "for the right camera); is it the right camera's file?");
  return CheckedRig(rig, left_path);
}

StereoRig ImportKalibrCamchain(const std::string& path) {
  const YamlNode root = ReadPlainYaml(path);
  StereoRig rig;
  cv::Size sizes[2];
  for (int i = 0; i < 2; ++i) {
    const YamlNode& cam = YamlField(root, "cam" + std::to_string(i), path);
    const std::string model = YamlString(YamlField(cam, "camera_model", path), path);
    CheckInput(model == "pinhole", path + ": key " + cam.name + ".camera_model is '" + model +
                                       "'; drogue reads only 'pinhole'");
    CheckDistortionModel(YamlString(YamlField(cam, "distortion_model", path), path), "radtan",
                         path + ": key " + cam.name + ".distortion_model");
    const auto f = YamlNumbers(YamlField(cam, "intrinsics", path), path, 4);
    const auto d = YamlNumbers(YamlField(cam, "distortion_coeffs", path), path, 4);
    const YamlNode& wh = YamlField(cam, "resolution", path);
    const auto side = [&](int k) {
      CheckInput(wh.kind == YamlNode::Kind::kSequence && wh.items.size() == 2,
                 path + ": key " + wh.name + " must be [width, height]");
      return YamlSide(wh.items[k], path);
    };
    sizes[i] = cv::Size(side(0), side(1));
    (i == 0 ? rig.K1 : rig.K2) = cv::Matx33d(f[0], 0, f[2], 0, f[1], f[3], 0, 0, 1);
    CheckFocalLengths(i == 0 ? rig.K1 : rig.K2, path + ": key " + cam.name + ".intrinsics");
    (i == 0 ? rig.D1 : rig.D2) = cv::Vec<double, 5>(d[0], d[1], d[2], d[3], 0);
  }
  CheckInput(sizes[0] == sizes[1], path + ": key cam1.resolution " + SizeText(sizes[1]) +
                                       " differs from cam0's " + SizeText(sizes[0]));
  rig.image_size = sizes[0];
  const YamlNode& T = YamlField(YamlField(root, "cam1", path), "T_cn_cnm1", path);
  CheckInput(T.kind == YamlNode::Kind::kSequence && T.items.size() == 4,
             path + ": key " + T.name + " must be 4 rows of 4 numbers");
  cv::Matx44d transform;
  for (int r = 0; r < 4; ++r) {
    const auto row = YamlNumbers(T.items[r], path, 4);
    for (int c = 0; c < 4; ++c) transform(r, c) = row[c];
  }
  CheckInput(transform(3, 0) == 0 && transform(3, 1) == 0 && transform(3, 2) == 0 &&
                 transform(3, 3) == 1,
             path + ": key " + T.name + ": the last row must be [0, 0, 0, 1]");
  rig.R = transform.get_minor<3, 3>(0, 0);
  rig.T_mm = kMmPerMetre * cv::Vec3d(transform(0, 3), transform(1, 3), transform(2, 3));
  return CheckedRig(rig, path);
}

StereoRig LoadAnyCalibration(const std::string& path, const std::string& second_path,
                             std::optional<cv::Size> image_size) {
  const CalibrationFormat format = DetectCalibrationFormat(path);
  CheckInput(second_path.empty() || format == CalibrationFormat::kOpenCvSample ||
                 format == CalibrationFormat::kRosCameraInfo,
             second_path + ": a second calibration file is read only with OpenCV "
                           "stereo_calib's intrinsics or a ROS camera_info; " + path + " is " +
                 CalibrationFormatName(format));
  StereoRig rig;
  switch (format) {
    case CalibrationFormat::kOpenCvSample:
      return ImportOpenCvStereoCalib(path, second_path, image_size);
    case CalibrationFormat::kBouguet:
      return ImportBouguetStereo(path, image_size);
    case CalibrationFormat::kCanonical:
      rig = ReadStereoRig(path);
      break;
    case CalibrationFormat::kRosCameraInfo:
      CheckInput(!second_path.empty(),
                 path + ": a ROS camera_info file holds one camera; give the right camera's "
                        "file too (--right, --calib-right)");
      rig = ImportRosStereo(path, second_path);
      break;
    case CalibrationFormat::kKalibr:
      rig = ImportKalibrCamchain(path);
      break;
  }
  if (image_size) CheckImageSize(rig, *image_size, path + ": the given image size");
  return rig;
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
