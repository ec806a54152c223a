#include "drogue/eval/groundtruth_box.h"

#include <cmath>

#include <opencv2/imgproc.hpp>

namespace drogue {

cv::Rect2d GroundTruthBox(const StereoRig& rig, const GroundTruthRow& truth,
                          double outline_diameter_mm, double depth_mm) {
  const cv::Vec3d axis = cv::normalize(truth.axis_in_left);
  const cv::Vec3d rim_center = cv::Vec3d(truth.center_in_left_mm) - depth_mm * axis;
  // Two unit vectors spanning the rim plane.
  const cv::Vec3d helper = std::abs(axis[0]) < 0.9 ? cv::Vec3d(1, 0, 0) : cv::Vec3d(0, 1, 0);
  const cv::Vec3d e1 = cv::normalize(axis.cross(helper));
  const cv::Vec3d e2 = axis.cross(e1);
  std::vector<cv::Point3d> circle;
  constexpr int kPoints = 180;
  for (int i = 0; i < kPoints; ++i) {
    const double a = 2 * CV_PI * i / kPoints;
    const cv::Vec3d p = rim_center + outline_diameter_mm / 2 * (std::cos(a) * e1 + std::sin(a) * e2);
    circle.emplace_back(p[0], p[1], p[2]);
  }
  const cv::Rect2d b = BoundingBoxPx(ProjectToLeft(rig, circle));
  // Box x, y are the first column and row indices: the outline's extreme pixels.
  return {std::floor(b.x), std::floor(b.y), std::ceil(b.br().x) - std::floor(b.x) + 1,
          std::ceil(b.br().y) - std::floor(b.y) + 1};
}

LocatedFrame GroundTruthBoxSource::Locate(const Locator& locator, const Dataset::Frame& frame) {
  LocatedFrame out;
  const std::optional<GroundTruthRow> truth = dataset_.GroundTruthFor(frame.id);
  const cv::Size size = locator.rig().image_size;
  const cv::Rect2d box = truth ? GroundTruthBox(locator.rig(), *truth) &
                                     cv::Rect2d(0, 0, size.width, size.height)
                               : cv::Rect2d();
  if (box.area() > 0) {
    out.located = locator.Locate(frame.left, frame.right, box);
  } else {
    out.message = "frame " + std::to_string(frame.id) + ": no ground truth for the box";
  }
  return out;
}

}  // namespace drogue
