// A box around the ground-truth drogue, for running stages 2-3 without stage 1
// (`drogue track --box-from-groundtruth`, `drogue experiment --box-from-groundtruth`).
#pragma once

#include <opencv2/core.hpp>

#include "drogue/camera/stereo_rig.h"
#include "drogue/dataset/dataset.h"
#include "drogue/dataset/groundtruth.h"
#include "drogue/pipeline/box_source.h"

namespace drogue {

// The bounding box, in the raw left image, of the circle of `outline_diameter_mm` about the
// drogue axis `depth_mm` in front of the ground-truth center (the rim plane, for a drogue
// whose coupling face lies depth_mm behind its rim). Defaults: the paper's drogue (200 mm
// rim, 120 mm deep) with the simulator's 20 mm rim annulus.
cv::Rect2d GroundTruthBox(const StereoRig& rig, const GroundTruthRow& truth,
                          double outline_diameter_mm = 240, double depth_mm = 120);

// Stage 1 replaced by the ground truth of `dataset`: a frame's box is GroundTruthBox (with
// its defaults) within the image; a frame without ground truth, or whose box lies outside
// the image, has no box.
class GroundTruthBoxSource : public BoxSource {
 public:
  explicit GroundTruthBoxSource(const Dataset& dataset) : dataset_(dataset) {}
  LocatedFrame Locate(const Locator& locator, const Dataset::Frame& frame) override;

 private:
  const Dataset& dataset_;
};

}  // namespace drogue
