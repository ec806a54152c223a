// The per-frame pipeline of stages 2 and 3 (DESIGN.md "Pipeline"): given a stereo pair and
// a box around the drogue in the raw left image, the drogue's center point.
//
//   box --compensate (track/resize.h)--> ROI box --roi (depth/roi_pair.h)--> rectified ROI
//   pair --segment--> ring mask --match (ORB + GMS)--> matches --stereo filter (rows,
//   disparity range, sub-pixel disparity)--> --depth (triangulate, gate, rasterize)-->
//   depth map --center (the method's estimator)--> center_px
//
// Methods that need no depth skip the matching and depth stages (stereo-model), and those
// that need no ROI pair skip it too (box, ellipse).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "drogue/camera/rectification.h"
#include "drogue/center/methods.h"
#include "drogue/dataset/results.h"
#include "drogue/depth/depth_map.h"
#include "drogue/depth/roi_pair.h"
#include "drogue/depth/segmentation.h"
#include "drogue/match/feature_match.h"
#include "drogue/match/rectified_filter.h"
#include "drogue/track/resize.h"

namespace drogue {

struct LocateOptions {
  std::string method = "stereo-model";  // a name of CenterMethodNames()
  bool compensate = true;           // expand the box by resize_scale x grid (section 3.2)
  CompensationOptions compensation;
  RoiPairOptions roi;
  SegmentationOptions segmentation;
  // Rectified ROIs share their rows: only keypoints a few rows apart are compared; the
  // FAST threshold is lower than ORB's 20 because a drogue's surface has little contrast.
  FeatureMatchOptions match = [] {
    FeatureMatchOptions o;
    o.row_band_px = 2;
    o.fast_threshold = 8;
    return o;
  }();
  RectifiedFilterOptions stereo;    // its disparity range is set per frame from `roi`
  DepthMapOptions depth;
  CenterOptions center;
  // With a depth hint (the tracked drogue's Z in the last frame), the right ROI covers only
  // the depths hint / (1 + t) .. hint * (1 + t) within roi's range, t = this: a narrower
  // right ROI and disparity search. 0.25 allows a 20 % change of distance a frame.
  double depth_hint_tolerance = 0.25;  // relative, > 0

  void Check() const;
};

// What stage 1 expects of this frame from the last ones (tracking); none when detecting.
struct LocateHint {
  // The drogue center's depth, mm: narrows the right ROI (depth_hint_tolerance).
  std::optional<double> depth_mm = std::nullopt;
  // The drogue outline's box, raw left px: where the outline search of a method that
  // measures the outline starts (CenterInput::expected_outline_box_px).
  std::optional<cv::Rect2d> outline_box_px = std::nullopt;
};

struct LocateResult {
  bool success = false;
  std::string message;
  cv::Rect2d roi_box_raw_px;        // the compensated box
  RoiPair roi;
  SegmentationResult segmentation;
  FeatureMatchResult matches;       // in ROI coordinates of each image
  RectifiedFilterResult stereo;     // in the common column frame (see locator.cc)
  DepthMapResult depth;
  CenterResult center;
  std::vector<std::pair<std::string, double>> timing_ms;  // stage -> ms, "total" last
};

// Throws InputError naming `what` unless the box (raw left px) has finite values, lies inside
// an image of `image_size` and is at least `min_size_px` wide and high.
void CheckBox(const cv::Rect2d& box, cv::Size image_size, double min_size_px,
              const std::string& what);

class Locator {
 public:
  // Checks the options and the rig and rectifies the rig once (with the whole images'
  // rectification maps when the method needs the ROI pair).
  Locator(const LocateOptions& options, const StereoRig& rig);

  // Runs the stages on one frame: 8-bit gray images of the rig's size (checked: InputError).
  LocateResult Locate(const cv::Mat& left_raw, const cv::Mat& right_raw,
                      const cv::Rect2d& box_raw_px, const LocateHint& hint = {}) const;

  // The results-format line of a located frame (a failure is a "lost" frame).
  FrameResult ToFrameResult(int frame, const LocateResult& located) const;

  const StereoRig& rig() const { return rig_; }
  const Rectification& rectification() const { return rect_; }
  const LocateOptions& options() const { return options_; }
  // Whether the method measures the drogue's outline (CenterResult::outline_box_px).
  bool MeasuresOutline() const { return estimator_->MeasuresOutline(); }

 private:
  void RunStages(const cv::Mat& left_raw, const cv::Mat& right_raw, const cv::Rect2d& box_raw_px,
                 const LocateHint& hint, LocateResult& out) const;

  LocateOptions options_;
  StereoRig rig_;
  Rectification rect_;
  std::unique_ptr<CenterEstimator> estimator_;
  RectificationMaps maps_;  // computed once when the method needs the ROI pair
};

}  // namespace drogue
