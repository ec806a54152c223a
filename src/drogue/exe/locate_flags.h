// The flags shared by the subcommands that run the locate pipeline (locate, track), mapped
// onto LocateOptions.
#pragma once

#include <string>

#include <CLI/CLI.hpp>
#include <opencv2/core.hpp>

#include "drogue/pipeline/locator.h"

namespace drogue {

// The help of --calib and --calib-right.
inline constexpr const char* kCalibHelp =
    "Calibration file: canonical YAML, OpenCV stereo_calib intrinsics, Calib_Results_stereo.m, "
    "Kalibr camchain.yaml or ROS camera_info (left; with --calib-right)";
inline constexpr const char* kCalibRightHelp =
    "Second calibration file: ROS's right camera_info, or OpenCV stereo_calib's extrinsics";

struct LocateFlags {
  LocateOptions options;

  // Adds --method, --features, --min-depth, --max-depth, --grid, --no-compensation.
  void Add(CLI::App& cmd);
  // The options, checked.
  LocateOptions ToOptions() const;
};

// Parses "x,y,w,h" (px; four decimal numbers as util/parse_number.h reads them) and checks it lies in an image of `image_size` with w and h at
// least `min_size_px`. Throws InputError naming the problem.
cv::Rect2d ParseBox(const std::string& text, cv::Size image_size, double min_size_px);

}  // namespace drogue
