// Stereo calibration from chessboard image pairs (Zhang's method as implemented by OpenCV).
//
// For each pair: cv::findChessboardCorners in both images (each search given up after
// `corner_timeout_s`, the pair then skipped), cv::cornerSubPix; then cv::calibrateCamera for
// each camera on the pairs where both boards were found, then cv::stereoCalibrate refining
// everything jointly from those mono solutions. Board points are laid out in the board's
// plane z = 0 with `square_mm` spacing, so T comes out in mm. The rig follows stereo_rig.h:
// X_right = R * X_left + T, OpenCV's pixel origin, k1 k2 p1 p2 k3 distortion.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "drogue/camera/stereo_rig.h"

namespace drogue {

struct ChessboardCalibrationOptions {
  // Inner corners of the board, columns x rows (OpenCV's samples: 9x6).
  cv::Size board_size = cv::Size(9, 6);
  // Side of one square, mm.
  double square_mm = 25.0;
  // Longest time one corner search may take, seconds; the pair is then skipped.
  double corner_timeout_s = 10.0;
  // Half-size of cornerSubPix's search window, pixels; keep it below half a square's side.
  int subpix_half_window_px = 11;
  // cv::CALIB_* flags for calibrateCamera and stereoCalibrate (e.g. CALIB_FIX_K3). Models
  // with more than 5 distortion coefficients (rational, thin prism, tilted) are refused.
  int calibration_flags = 0;
  // Pairs with the board found in both images needed to calibrate.
  int min_pairs = 3;

  // Throws InputError naming the field.
  void Check() const;
};

// What happened to one image pair, in input order.
struct ChessboardPair {
  std::string left_path;
  std::string right_path;
  bool found_left = false;   // all corners found in the left image
  bool found_right = false;  // all corners found in the right image
  bool timed_out = false;    // a corner search was given up after corner_timeout_s
  bool used = false;         // found in both images, so part of the calibration
  // Reprojection RMS of this pair after the stereo calibration, pixels (used pairs only).
  double rms_left_px = 0;
  double rms_right_px = 0;
};

struct ChessboardCalibrationResult {
  bool success = false;
  std::string message;
  StereoRig rig;
  double rms_left_px = 0;    // calibrateCamera's RMS of the left camera alone, pixels
  double rms_right_px = 0;   // the same for the right camera, pixels
  double rms_stereo_px = 0;  // stereoCalibrate's RMS over both cameras, pixels
  std::vector<ChessboardPair> pairs;
  int used_pairs = 0;
  int skipped_pairs = 0;
};

// Called after each pair's corner search with the pair's index (0-based), the pair count and
// the pair.
using ChessboardProgress =
    std::function<void(int index, int count, const ChessboardPair& pair)>;

// The paths matching a shell pattern (glob(3): * ? [...]), sorted; empty if none. Used to
// pair calibration images by order. (cv::glob knows only * and ?, not left[0-9]*.jpg.)
std::vector<std::string> GlobSorted(const std::string& pattern);

// Calibrates the rig from image pairs (left_paths[i], right_paths[i]). Throws InputError for
// different or zero path counts, an unreadable image, or images of different sizes (the
// message names the file). Too few usable pairs is success = false.
ChessboardCalibrationResult CalibrateStereoChessboard(const ChessboardCalibrationOptions& options,
                                                      const std::vector<std::string>& left_paths,
                                                      const std::vector<std::string>& right_paths,
                                                      const ChessboardProgress& progress = {});

}  // namespace drogue
