#include "drogue/sim/stage_truth.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace drogue {
namespace {

cv::Vec3d ToLeft(const DroguePose& pose, const cv::Vec3d& in_drogue_mm) {
  return pose.rotation_left_from_drogue * in_drogue_mm + pose.rim_center_in_left_mm;
}

cv::Point2d ProjectRectifiedLeft(const Rectification& rect, const cv::Vec3d& in_left_mm) {
  const cv::Vec3d p = rect.R1 * in_left_mm;
  return {rect.focal_px * p[0] / p[2] + rect.cx_px, rect.focal_px * p[1] / p[2] + rect.cy_px};
}

// Positions along the line where the image of the circle of `radius_mm` at z_d = `z_mm`
// crosses it: sign changes of the signed distance on a fine angle grid, refined by bisection.
std::vector<double> CircleCrossings(const Rectification& rect, const DroguePose& pose,
                                    double radius_mm, double z_mm, MidlineAxis axis,
                                    double line_px) {
  const bool horizontal = axis == MidlineAxis::kHorizontal;
  auto point = [&](double angle) {
    return ProjectRectifiedLeft(
        rect, ToLeft(pose, {radius_mm * std::cos(angle), radius_mm * std::sin(angle), z_mm}));
  };
  auto across = [&](double angle) {
    const cv::Point2d p = point(angle);
    return (horizontal ? p.y : p.x) - line_px;
  };
  constexpr int kSteps = 3600;
  std::vector<double> crossings;
  for (int i = 0; i < kSteps; ++i) {
    double a = 2 * CV_PI * i / kSteps, b = 2 * CV_PI * (i + 1) / kSteps;
    double fa = across(a);
    if ((fa > 0) == (across(b) > 0)) continue;
    for (int k = 0; k < 60; ++k) {
      const double m = 0.5 * (a + b), fm = across(m);
      if ((fm > 0) == (fa > 0)) {
        a = m;
        fa = fm;
      } else {
        b = m;
      }
    }
    const cv::Point2d p = point(0.5 * (a + b));
    crossings.push_back(horizontal ? p.x : p.y);
  }
  std::sort(crossings.begin(), crossings.end());
  return crossings;
}

}  // namespace

const char* SurfaceLabelName(SurfaceLabel label) {
  switch (label) {
    case SurfaceLabel::kBackground: return "background";
    case SurfaceLabel::kRim: return "rim";
    case SurfaceLabel::kWall: return "wall";
    case SurfaceLabel::kCoupling: return "coupling";
    case SurfaceLabel::kHole: return "hole";
    case SurfaceLabel::kStrut: return "strut";
  }
  return "";
}

PixelTruth TruthAtRectifiedLeftPx(const Rectification& rect, const DrogueModel& model,
                                  const DroguePose& pose, cv::Point2d left_rectified_px) {
  const cv::Vec3d in_rect(left_rectified_px.x - rect.cx_px, left_rectified_px.y - rect.cy_px,
                          rect.focal_px);
  const cv::Matx33d drogue_from_left = pose.rotation_left_from_drogue.t();
  const cv::Vec3d direction = cv::normalize(drogue_from_left * (rect.R1.t() * in_rect));
  const cv::Vec3d origin = drogue_from_left * (-pose.rim_center_in_left_mm);
  const DrogueHit hit = IntersectDrogue(model, origin, direction);
  PixelTruth truth;
  const cv::Vec3d& p = hit.point_in_drogue_mm;
  switch (hit.surface) {
    case DrogueSurface::kNone: return truth;
    case DrogueSurface::kRimAnnulus:
      truth.label = OnStrut(model, p) ? SurfaceLabel::kStrut : SurfaceLabel::kRim;
      break;
    case DrogueSurface::kFunnel:
      truth.label = OnStrut(model, p) ? SurfaceLabel::kStrut : SurfaceLabel::kWall;
      break;
    case DrogueSurface::kCouplingFace:
      truth.label = std::hypot(p[0], p[1]) < model.hole_diameter_mm / 2 ? SurfaceLabel::kHole
                                                                         : SurfaceLabel::kCoupling;
      break;
  }
  const cv::Vec3d in_left = ToLeft(pose, p);
  truth.depth_mm = in_left[2];
  truth.disparity_px = rect.DisparityAtDepth((rect.R1 * in_left)[2]);
  return truth;
}

std::optional<std::array<double, 4>> TrueRingEdgesPx(const Rectification& rect,
                                                     const DrogueModel& model,
                                                     const DroguePose& pose, MidlineAxis axis,
                                                     double line_px) {
  const std::vector<double> rim =
      CircleCrossings(rect, pose, model.RimRadiusMm(), 0, axis, line_px);
  const std::vector<double> throat =
      CircleCrossings(rect, pose, model.ThroatRadiusMm(), model.depth_mm, axis, line_px);
  if (rim.size() != 2 || throat.size() != 2) return std::nullopt;
  return std::array<double, 4>{rim[0], throat[0], throat[1], rim[1]};
}

cv::Point2d TrueCenterRectifiedPx(const Rectification& rect, const DrogueModel& model,
                                  const DroguePose& pose) {
  return ProjectRectifiedLeft(rect, ToLeft(pose, {0, 0, model.depth_mm}));
}

}  // namespace drogue
