// `drogue calib convert|show` (calibration files) and `drogue calibrate` (chessboard pairs).
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>
#include <opencv2/calib3d.hpp>

#include "drogue/camera/calibration_import.h"
#include "drogue/camera/calibration_io.h"
#include "drogue/camera/chessboard_calibration.h"
#include "drogue/exe/commands.h"
#include "drogue/exe/flag_checks.h"
#include "drogue/util/error.h"
#include "drogue/util/file.h"
#include "drogue/util/image_io.h"

namespace drogue {
namespace {

using nlohmann::json;

struct CalibArgs {
  std::string in_path;
  std::string extrinsics_path;
  std::string right_path;  // ROS: the right camera_info
  std::string image_size;  // WxH, "" if not given
  std::string images_glob;
  std::string out_path;
  bool json = false;
};

// Loads any supported format and checks it against the images, if given.
StereoRig LoadChecked(const CalibArgs& args) {
  std::optional<cv::Size> image_size;
  if (!args.image_size.empty()) image_size = ParseImageSize(args.image_size, "--image-size");
  CheckInput(args.extrinsics_path.empty() || args.right_path.empty(),
             "--extrinsics and --right: give one (OpenCV stereo_calib's or ROS's second file)");
  const StereoRig rig = LoadAnyCalibration(
      args.in_path, args.right_path.empty() ? args.extrinsics_path : args.right_path, image_size);
  if (!args.images_glob.empty()) {
    const std::vector<std::string> paths = GlobSorted(args.images_glob);
    CheckInput(!paths.empty(), "--images '" + args.images_glob + "': no file matches");
    for (const std::string& path : paths) {
      const cv::Mat image = ReadGrayImage(path);
      CheckImageSize(rig, image.size(), path + " (vs " + args.in_path + ")");
    }
  }
  return rig;
}

struct Rotation {
  double angle_deg = 0;
  cv::Vec3d axis;  // unit, zero when there is no rotation
};

Rotation RotationOf(const StereoRig& rig) {
  cv::Vec3d rvec;
  cv::Rodrigues(rig.R, rvec);
  const double angle = cv::norm(rvec);
  return {rig.RotationAngleDeg(), angle > 0 ? rvec / angle : cv::Vec3d()};
}

json CameraJson(const cv::Matx33d& K, const cv::Vec<double, 5>& D) {
  return {{"fx_px", K(0, 0)},
          {"fy_px", K(1, 1)},
          {"cx_px", K(0, 2)},
          {"cy_px", K(1, 2)},
          {"skew_px", K(0, 1)},
          {"distortion_k1_k2_p1_p2_k3", {D[0], D[1], D[2], D[3], D[4]}}};
}

json RigJson(const StereoRig& rig) {
  const Rotation rotation = RotationOf(rig);
  const cv::Vec3d right_center = rig.RightCenterInLeftMm();
  json R = json::array();
  for (int r = 0; r < 3; ++r) R.push_back({rig.R(r, 0), rig.R(r, 1), rig.R(r, 2)});
  return {{"image_size", {rig.image_size.width, rig.image_size.height}},
          {"left", CameraJson(rig.K1, rig.D1)},
          {"right", CameraJson(rig.K2, rig.D2)},
          {"baseline_mm", rig.BaselineMm()},
          {"rotation_deg", rotation.angle_deg},
          {"rotation_axis", {rotation.axis[0], rotation.axis[1], rotation.axis[2]}},
          {"right_center_in_left_mm", {right_center[0], right_center[1], right_center[2]}},
          {"R", R},
          {"T_mm", {rig.T_mm[0], rig.T_mm[1], rig.T_mm[2]}}};
}

void PrintCamera(const char* name, const cv::Matx33d& K, const cv::Vec<double, 5>& D) {
  std::printf("%s camera: focal length fx %.3f px, fy %.3f px; principal point (%.3f, %.3f) px;"
              " skew %.3g px\n",
              name, K(0, 0), K(1, 1), K(0, 2), K(1, 2), K(0, 1));
  std::printf("  distortion: k1 %.6g, k2 %.6g, p1 %.6g, p2 %.6g, k3 %.6g\n", D[0], D[1], D[2],
              D[3], D[4]);
}

void RunShow(const CalibArgs& args) {
  const StereoRig rig = LoadChecked(args);
  const std::string format = CalibrationFormatName(DetectCalibrationFormat(args.in_path));
  if (args.json) {
    json out = RigJson(rig);
    out["file"] = args.in_path;
    out["format"] = format;
    std::cout << out.dump(2) << "\n";
    return;
  }
  const Rotation rotation = RotationOf(rig);
  const cv::Vec3d right_center = rig.RightCenterInLeftMm();
  std::printf("%s (%s format)\n", args.in_path.c_str(), format.c_str());
  std::printf("image size: %d x %d px\n", rig.image_size.width, rig.image_size.height);
  PrintCamera("left", rig.K1, rig.D1);
  PrintCamera("right", rig.K2, rig.D2);
  std::printf("baseline: %.3f mm\n", rig.BaselineMm());
  std::printf("rotation left to right: %.4f deg about the axis (%.4f, %.4f, %.4f)\n",
              rotation.angle_deg, rotation.axis[0], rotation.axis[1], rotation.axis[2]);
  std::printf("right camera center in the left camera frame: (%.3f, %.3f, %.3f) mm\n",
              right_center[0], right_center[1], right_center[2]);
  std::printf("T (X_right = R X_left + T): (%.5f, %.5f, %.5f) mm\n", rig.T_mm[0], rig.T_mm[1],
              rig.T_mm[2]);
}

void RunConvert(const CalibArgs& args) {
  const StereoRig rig = LoadChecked(args);
  AtomicOutput out(args.out_path, false);
  WriteStereoRig(rig, out.temp_path());
  out.Commit();
  std::cout << json{{"in", args.in_path},
                    {"format", CalibrationFormatName(DetectCalibrationFormat(args.in_path))},
                    {"out", args.out_path},
                    {"image_size", {rig.image_size.width, rig.image_size.height}},
                    {"baseline_mm", rig.BaselineMm()}}
                   .dump()
            << "\n";
}

void AddCalibInputOptions(CLI::App* sub, CalibArgs& args) {
  sub->add_option("FILE", args.in_path,
                  "Calibration file: the canonical YAML (K1 D1 K2 D2 R T image_width "
                  "image_height), OpenCV stereo_calib's intrinsics.yml (M1 D1 M2 D2), the "
                  "MATLAB toolbox's Calib_Results_stereo.m, Kalibr's camchain.yaml or ROS "
                  "camera_calibration's left camera_info (with --right); told apart by content")
      ->required();
  sub->add_option("--extrinsics", args.extrinsics_path,
                  "OpenCV stereo_calib's extrinsics.yml (R T) for an intrinsics.yml; T must be "
                  "in mm (run the sample with -s = square side in mm)");
  sub->add_option("--right", args.right_path,
                  "ROS camera_calibration's right camera_info YAML, for a left one (the "
                  "baseline comes from its projection_matrix, metres)");
  sub->add_option("--image-size", args.image_size,
                  "Image size WxH, e.g. 1936x1456, for files that lack it (OpenCV's sample); "
                  "must agree with the file where it has one");
  sub->add_option("--images", args.images_glob,
                  "Shell pattern (quoted) of images the calibration is for; each must have "
                  "the calibration's image size");
}

struct CalibrateArgs {
  std::string left_glob;
  std::string right_glob;
  std::string board = "9x6";
  double square_mm = 0;
  double corner_timeout_s = 10.0;
  std::string out_path;
};

std::string FileName(const std::string& path) { return path.substr(path.find_last_of('/') + 1); }

void RunCalibrate(const CalibrateArgs& args) {
  ChessboardCalibrationOptions options;
  options.board_size = ParseImageSize(args.board, "--board");
  options.square_mm = args.square_mm;
  options.corner_timeout_s = args.corner_timeout_s;
  options.Check();
  const std::vector<std::string> left = GlobSorted(args.left_glob);
  const std::vector<std::string> right = GlobSorted(args.right_glob);
  CheckInput(!left.empty(), "--left '" + args.left_glob + "': no file matches");
  CheckInput(!right.empty(), "--right '" + args.right_glob + "': no file matches");
  CheckInput(left.size() == right.size(),
             "--left matches " + std::to_string(left.size()) + " files but --right " +
                 std::to_string(right.size()) + "; pairs are made by sorted order");

  const ChessboardCalibrationResult result = CalibrateStereoChessboard(
      options, left, right, [](int index, int count, const ChessboardPair& pair) {
        const char* status = pair.used          ? "board found in both"
                             : pair.timed_out   ? "corner search timed out, skipped"
                             : !pair.found_left ? "board not found in left, skipped"
                                                : "board not found in right, skipped";
        std::fprintf(stderr, "drogue calibrate: pair %d/%d %s %s: %s\n", index + 1, count,
                     FileName(pair.left_path).c_str(), FileName(pair.right_path).c_str(), status);
      });
  CheckInput(result.success, "calibration failed: " + result.message);
  AtomicOutput out(args.out_path, false);
  WriteStereoRig(result.rig, out.temp_path());
  out.Commit();
  std::fprintf(stderr, "drogue calibrate: %s; stereo RMS %.4f px, baseline %.3f mm; wrote %s\n",
               result.message.c_str(), result.rms_stereo_px, result.rig.BaselineMm(),
               args.out_path.c_str());

  json pairs = json::array();
  for (const ChessboardPair& pair : result.pairs) {
    json p = {{"left", pair.left_path},       {"right", pair.right_path},
              {"used", pair.used},            {"found_left", pair.found_left},
              {"found_right", pair.found_right}, {"timed_out", pair.timed_out}};
    if (pair.used) {
      p["rms_left_px"] = pair.rms_left_px;
      p["rms_right_px"] = pair.rms_right_px;
    }
    pairs.push_back(p);
  }
  std::cout << json{{"out", args.out_path},
                    {"pairs_used", result.used_pairs},
                    {"pairs_skipped", result.skipped_pairs},
                    {"rms_left_px", result.rms_left_px},
                    {"rms_right_px", result.rms_right_px},
                    {"rms_stereo_px", result.rms_stereo_px},
                    {"baseline_mm", result.rig.BaselineMm()},
                    {"image_size", {result.rig.image_size.width, result.rig.image_size.height}},
                    {"pairs", pairs}}
                   .dump(2)
            << "\n";
}

}  // namespace

void AddCalibCommand(CLI::App& app) {
  CLI::App* calib = app.add_subcommand(
      "calib", "Calibration files: convert a foreign format to drogue's canonical file, or "
               "show a rig in words");
  calib->require_subcommand(1);

  auto convert_args = std::make_shared<CalibArgs>();
  CLI::App* convert = calib->add_subcommand(
      "convert",
      "Reads a stereo calibration (canonical, OpenCV stereo_calib sample, MATLAB "
      "Calib_Results_stereo.m, Kalibr camchain.yaml, or ROS camera_info left + --right) and "
      "writes drogue's canonical YAML (image_width image_height "
      "K1 D1 K2 D2 R T, T in mm, X_right = R X_left + T). Prints one JSON line. A file with a "
      "missing or ill-formed entry, a wrong matrix size, a non-finite value or a non-positive "
      "focal length is refused with one line naming the file and the entry (exit 2).");
  AddCalibInputOptions(convert, *convert_args);
  convert->add_option("--out", convert_args->out_path, "Canonical calibration file to write")
      ->required();
  convert->callback([convert_args] { RunConvert(*convert_args); });

  auto show_args = std::make_shared<CalibArgs>();
  CLI::App* show = calib->add_subcommand(
      "show",
      "Prints a stereo calibration in words: image size, each camera's focal lengths, "
      "principal point and distortion, the baseline (mm), the rotation between the cameras "
      "(angle in degrees and axis) and the right camera's position in the left camera frame "
      "(mm). Reads the same formats as convert.");
  AddCalibInputOptions(show, *show_args);
  show->add_flag("--json", show_args->json, "Print one JSON object instead of words");
  show->callback([show_args] { RunShow(*show_args); });
}

void AddCalibrateCommand(CLI::App& app) {
  auto args = std::make_shared<CalibrateArgs>();
  CLI::App* sub = app.add_subcommand(
      "calibrate",
      "Stereo calibration from chessboard image pairs. The two shell patterns (quote them) "
      "are expanded and sorted, and pairs are made by order. In each pair the board's inner "
      "corners are searched (each search given up after --corner-timeout seconds) and refined "
      "to sub-pixel; each camera is calibrated alone, then both jointly with their relative "
      "pose. Pairs where the board is not found in both images are skipped. A progress line "
      "per pair goes to stderr; stdout gets a JSON object with the RMS reprojection error of "
      "each camera and of the stereo calibration (px), per-pair errors and the baseline (mm). "
      "Writes the canonical calibration file.");
  sub->add_option("--left", args->left_glob, "Shell pattern of the left images, e.g. 'left*.png'")
      ->required();
  sub->add_option("--right", args->right_glob, "Shell pattern of the right images")->required();
  sub->add_option("--board", args->board,
                  "Inner corners of the board, COLSxROWS (a board of 10x7 squares has 9x6)")
      ->capture_default_str();
  sub->add_option("--square", args->square_mm, "Side of one square, mm (sets the unit of T)")
      ->check(NumberIn(1e-3, 1e4))
      ->required();
  sub->add_option("--corner-timeout", args->corner_timeout_s,
                  "Longest corner search per image, seconds; the pair is then skipped")
      ->check(NumberIn(1e-3, 3600))
      ->capture_default_str();
  sub->add_option("--out", args->out_path, "Canonical calibration file to write")->required();
  sub->callback([args] { RunCalibrate(*args); });
}

}  // namespace drogue
