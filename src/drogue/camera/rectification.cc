#include "drogue/camera/rectification.h"

#include <cmath>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "drogue/util/error.h"

namespace drogue {
namespace {

const cv::Matx33d& K(const StereoRig& rig, Camera camera) {
  return camera == Camera::kLeft ? rig.K1 : rig.K2;
}
const cv::Vec<double, 5>& D(const StereoRig& rig, Camera camera) {
  return camera == Camera::kLeft ? rig.D1 : rig.D2;
}
const cv::Matx33d& RectRotation(const Rectification& rect, Camera camera) {
  return camera == Camera::kLeft ? rect.R1 : rect.R2;
}
// The rectified camera matrix, the same for both cameras under CALIB_ZERO_DISPARITY.
cv::Matx33d RectifiedK(const Rectification& rect) {
  return {rect.focal_px, 0, rect.cx_px, 0, rect.focal_px, rect.cy_px, 0, 0, 1};
}

}  // namespace

Rectification ComputeRectification(const StereoRig& rig) {
  rig.Check();
  cv::Mat R1, R2, P1, P2, Q;
  cv::stereoRectify(rig.K1, rig.D1, rig.K2, rig.D2, rig.image_size, rig.R, rig.T_mm, R1, R2, P1,
                    P2, Q, cv::CALIB_ZERO_DISPARITY, 0);
  Rectification rect;
  rect.R1 = cv::Matx33d(R1);
  rect.R2 = cv::Matx33d(R2);
  rect.P1 = cv::Matx34d(P1);
  rect.P2 = cv::Matx34d(P2);
  CheckInput(std::abs(rect.P2(1, 3)) < 1e-9 * std::abs(rect.P2(0, 3)) && rect.P2(0, 3) < 0,
             "calibration: the right camera is not to the right of the left one (vertical or "
             "mirrored rigs are not supported)");
  rect.focal_px = rect.P1(0, 0);
  rect.cx_px = rect.P1(0, 2);
  rect.cy_px = rect.P1(1, 2);
  rect.baseline_mm = -rect.P2(0, 3) / rect.focal_px;
  return rect;
}

std::vector<cv::Point2d> RawToRectified(const StereoRig& rig, const Rectification& rect,
                                        Camera camera, const std::vector<cv::Point2d>& raw_px) {
  std::vector<cv::Point2d> out;
  if (raw_px.empty()) return out;
  cv::undistortPoints(raw_px, out, K(rig, camera), D(rig, camera), RectRotation(rect, camera),
                      RectifiedK(rect),
                      cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100,
                                       1e-10));
  return out;
}

std::vector<cv::Point2d> RectifiedToRaw(const StereoRig& rig, const Rectification& rect,
                                        Camera camera,
                                        const std::vector<cv::Point2d>& rectified_px) {
  std::vector<cv::Point2d> out;
  if (rectified_px.empty()) return out;
  // Rays in the rectified frame, rotated back into the camera frame, then projected.
  const cv::Matx33d camera_from_rect = RectRotation(rect, camera).t();
  std::vector<cv::Point3d> rays;
  rays.reserve(rectified_px.size());
  for (const cv::Point2d& p : rectified_px) {
    rays.emplace_back((p.x - rect.cx_px) / rect.focal_px, (p.y - rect.cy_px) / rect.focal_px, 1.0);
  }
  cv::Vec3d rvec;
  cv::Rodrigues(camera_from_rect, rvec);
  cv::projectPoints(rays, rvec, cv::Vec3d(0, 0, 0), K(rig, camera), D(rig, camera), out);
  return out;
}

cv::Mat RemapRectifiedRoi(const cv::Mat& raw_image, const StereoRig& rig,
                          const Rectification& rect, Camera camera, cv::Rect roi_rectified_px) {
  CV_Assert(roi_rectified_px.width > 0 && roi_rectified_px.height > 0);
  // The rectified camera with its principal point moved so that the ROI's corner is (0, 0).
  cv::Matx33d shifted = RectifiedK(rect);
  shifted(0, 2) -= roi_rectified_px.x;
  shifted(1, 2) -= roi_rectified_px.y;
  cv::Mat map_x, map_y, out;
  cv::initUndistortRectifyMap(K(rig, camera), D(rig, camera), RectRotation(rect, camera), shifted,
                              roi_rectified_px.size(), CV_32FC1, map_x, map_y);
  cv::remap(raw_image, out, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0));
  return out;
}

cv::Point3d TriangulateRectified(const Rectification& rect, cv::Point2d left_rectified_px,
                                 double disparity_px) {
  const double scale = rect.baseline_mm / disparity_px;
  const cv::Vec3d in_rect(scale * (left_rectified_px.x - rect.cx_px),
                          scale * (left_rectified_px.y - rect.cy_px), scale * rect.focal_px);
  const cv::Vec3d in_left = rect.R1.t() * in_rect;
  return {in_left[0], in_left[1], in_left[2]};
}

}  // namespace drogue
