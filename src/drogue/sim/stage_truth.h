// Ground truth of the intermediates of the paper's stages 2-3 (section 2.2-2.3), in the
// rectified left image of the pipeline (camera/rectification.h), computed exactly from the
// drogue model and its pose: what each rectified left pixel sees (label, depth, disparity;
// the same ray cast as the renderer, renderer.h, without the probe and the background
// plane), and where a midline crosses the ring cone's edges.
//
// The ring cone is the funnel wall, from the rim circle (z_d = 0) to the throat circle
// (z_d = depth_mm): along a midline, X1 and X4 are its crossings of the projected rim circle,
// X2 and X3 those of the projected throat circle, in ascending order (paper eq. 2's X1..X4).
// The funnel's inside is wholly visible from the rig for the attitudes of the scenarios, so
// both circles are image edges of the ring.
#pragma once

#include <array>
#include <optional>

#include <opencv2/core.hpp>

#include "drogue/camera/rectification.h"
#include "drogue/sim/drogue_model.h"

namespace drogue {

enum class SurfaceLabel { kBackground, kRim, kWall, kCoupling, kHole, kStrut };
inline constexpr int kNumSurfaceLabels = 6;
// "background", "rim", "wall", "coupling", "hole", "strut".
const char* SurfaceLabelName(SurfaceLabel label);

struct PixelTruth {
  SurfaceLabel label = SurfaceLabel::kBackground;  // kRim: the flat rim annulus; kWall: the
                                                   // funnel; kCoupling: the face off the hole
  double depth_mm = 0;      // z of the hit point in the left camera frame, mm (0: background)
  double disparity_px = 0;  // its rectified disparity f * B / z_rectified, px (0: background)
};

// What the ray through the rectified left pixel position `left_rectified_px` hits.
PixelTruth TruthAtRectifiedLeftPx(const Rectification& rect, const DrogueModel& model,
                                  const DroguePose& pose, cv::Point2d left_rectified_px);

enum class MidlineAxis { kHorizontal, kVertical };

// X1..X4 along the rectified left row y = `line_px` (kHorizontal: the edges are x, px) or
// column x = `line_px` (kVertical: the edges are y, px); nullopt when the line misses the
// throat circle's image.
std::optional<std::array<double, 4>> TrueRingEdgesPx(const Rectification& rect,
                                                     const DrogueModel& model,
                                                     const DroguePose& pose, MidlineAxis axis,
                                                     double line_px);

// The coupling center (the ground-truth point) in the rectified left image, px.
cv::Point2d TrueCenterRectifiedPx(const Rectification& rect, const DrogueModel& model,
                                  const DroguePose& pose);

}  // namespace drogue
