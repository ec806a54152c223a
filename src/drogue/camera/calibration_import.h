// Importing stereo calibrations made by other tools into a StereoRig.
//
// Two foreign formats, both with the convention X_right = R * X_left + T of stereo_rig.h and
// both with OpenCV's pixel origin (integer coordinates are pixel centers, (0,0) is the center
// of the upper-left pixel), so their matrices are taken over unchanged:
//
// - OpenCV's stereo_calib sample (samples/cpp/stereo_calib.cpp): intrinsics.yml with M1 D1
//   M2 D2 and extrinsics.yml with R T (its R1 R2 P1 P2 Q are ignored). T is in the unit of
//   the sample's square size (-s): give it in mm. The sample stores no image size. D may
//   have 4, 5, 8, 12 or 14 coefficients; drogue's lens model is k1 k2 p1 p2 k3, so the
//   coefficients beyond the fifth (rational k4 k5 k6, thin prism, tilt) must be zero. The
//   sample as shipped with OpenCV 4.6 frees k6 (CALIB_RATIONAL_MODEL without CALIB_FIX_K6):
//   such a file is refused rather than silently approximated.
//
// - The Camera Calibration Toolbox for MATLAB (J.-Y. Bouguet), Calib_Results_stereo.m:
//   statements `fc_left = [ fx ; fy ];`, `cc_left = [ cx ; cy ];`, `alpha_c_left = a;`,
//   `kc_left = [ k1 ; k2 ; p1 ; p2 ; k3 ];`, the same with _right, `om = [ ... ];` (Rodrigues
//   vector, R = rodrigues(om)), `T = [ ... ];` (unit of the board's squares, mm) and
//   optionally `nx = W;` `ny = H;`. K = [fx, alpha_c * fx, cx; 0, fy, cy; 0, 0, 1]. The
//   toolbox's origin is the center of the upper-left pixel like OpenCV's, so cc maps to
//   K(0,2), K(1,2) unchanged; kc has OpenCV's order. (A MATLAB Computer Vision Toolbox
//   export is 1-based instead and would need cx - 1, cy - 1; it is not read here.) Comments
//   (%), blank lines and other variables are ignored.
//
// - ROS camera_calibration's stereo output: two sensor_msgs/CameraInfo YAML files, left and
//   right, each with image_width, image_height, camera_matrix (K), distortion_model
//   (plumb_bob only: OpenCV's k1 k2 p1 p2 k3, the other models are refused by name),
//   distortion_coefficients (D, 1x5), rectification_matrix (R_i) and projection_matrix (P_i),
//   each matrix as {rows, cols, data}. K and D are those of the raw image, with OpenCV's pixel
//   origin (camera_calibration calibrates with OpenCV), so they are taken over unchanged.
//   R_i rotates camera i's frame into the common rectified frame; P_i = K_i' [I | t_i]
//   projects a point X_rect of the left rectified frame into camera i's rectified image, with
//   t_i = K_i'^-1 P_i(:,3) in metres (for the right camera of a horizontal pair
//   P(0,3) = -fx' * baseline). So X_i = R_i^T (X_rect + t_i) and, eliminating X_rect,
//   X_right = R_2^T R_1 X_left + R_2^T (t_2 - t_1): R = R_2^T R_1, T = 1000 R_2^T (t_2 - t_1) mm.
// - Kalibr's camchain.yaml: cam0 (left) and cam1 (right), each with camera_model pinhole,
//   intrinsics [fu, fv, pu, pv] (K = [fu 0 pu; 0 fv pv; 0 0 1], OpenCV's pixel origin: Kalibr
//   finds the target's corners with OpenCV and projects u = fu x + pu), distortion_model
//   radtan with distortion_coeffs [k1, k2, r1, r2] (OpenCV's k1 k2 p1 p2, k3 = 0; equidistant,
//   fov and the other models are refused by name) and resolution [w, h]; cam1's T_cn_cnm1,
//   4x4, maps cam0's frame into cam1's, metres: X_cam1 = T_cn_cnm1 X_cam0, so R is its
//   upper-left 3x3 and T = 1000 x its last column (mm). Further cameras are ignored.
//
// Both are plain YAML, read by camera/plain_yaml.h.
//
// Every importer checks the rig (StereoRig::Check) and throws InputError naming the file and
// the key or variable for a missing or ill-formed entry, a wrong size, a non-finite value or
// a non-positive focal length.
#pragma once

#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "drogue/camera/stereo_rig.h"

namespace drogue {

enum class CalibrationFormat {
  kCanonical,     // calibration_io.h: image_width image_height K1 D1 K2 D2 R T
  kOpenCvSample,  // M1 D1 M2 D2 (+ R T, here or in a separate extrinsics file)
  kBouguet,       // Calib_Results_stereo.m
  kRosCameraInfo,  // ROS camera_calibration: left camera_info YAML (+ the right one)
  kKalibr,         // Kalibr camchain.yaml
};

// "canonical", "opencv-stereo-calib", "bouguet-matlab", "ros-camera-info" or "kalibr".
std::string CalibrationFormatName(CalibrationFormat format);

// Tells the format from the file's content: an OpenCV FileStorage file (it starts with
// %YAML, <?xml or {) with K1 is canonical, with M1 the OpenCV sample's; anything else
// mentioning fc_left is a Bouguet file; any other is read as plain YAML, with camera_matrix a
// ROS camera_info, with cam0 a Kalibr camchain. Throws InputError for an unreadable or
// unrecognized file.
CalibrationFormat DetectCalibrationFormat(const std::string& path);

// Reads the OpenCV sample's files. R and T are read from `extrinsics_path`, or from
// `intrinsics_path` when `extrinsics_path` is empty. The image size comes from
// `image_size`, or from image_width/image_height keys in either file; if both are given they
// must agree; if neither, InputError saying so.
StereoRig ImportOpenCvStereoCalib(const std::string& intrinsics_path,
                                  const std::string& extrinsics_path,
                                  std::optional<cv::Size> image_size = {});

// Reads a Bouguet Calib_Results_stereo.m. The image size comes from `image_size` or nx, ny
// (if both, they must agree; if neither, InputError).
StereoRig ImportBouguetStereo(const std::string& path, std::optional<cv::Size> image_size = {});

// Reads ROS camera_calibration's left and right camera_info files.
StereoRig ImportRosStereo(const std::string& left_path, const std::string& right_path);

// Reads a Kalibr camchain.yaml.
StereoRig ImportKalibrCamchain(const std::string& path);

// Reads any of the formats (DetectCalibrationFormat). `second_path` is the second file of a
// two-file format: the OpenCV sample's extrinsics (optional) or ROS's right camera_info
// (required); given for another format it is an error. `image_size`, if given, must match the
// file's where it has one.
StereoRig LoadAnyCalibration(const std::string& path, const std::string& second_path = "",
                             std::optional<cv::Size> image_size = {});

// Parses "WxH" (e.g. "1936x1456") into a size; throws InputError naming `what`.
cv::Size ParseImageSize(const std::string& text, const std::string& what);

}  // namespace drogue
