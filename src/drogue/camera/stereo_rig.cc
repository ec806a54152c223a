#include "drogue/camera/stereo_rig.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <opencv2/calib3d.hpp>

#include "drogue/util/error.h"

namespace drogue {
namespace {

template <typename M>
void CheckFinite(const M& m, const std::string& name) {
  for (int i = 0; i < M::rows * M::cols; ++i) {
    CheckInput(std::isfinite(m.val[i]), "calibration: " + name + " has a non-finite value");
  }
}

void CheckCameraMatrix(const cv::Matx33d& K, cv::Size image_size, const std::string& name) {
  CheckFinite(K, name);
  CheckInput(K(0, 0) > 0 && K(1, 1) > 0, "calibration: " + name + " has a non-positive focal length");
  CheckInput(K(0, 0) <= kMaxFocalLengthPx && K(1, 1) <= kMaxFocalLengthPx,
             "calibration: " + name + " has a focal length above " +
                 std::to_string(static_cast<int>(kMaxFocalLengthPx)) + " px");
  const double w = image_size.width, h = image_size.height;
  CheckInput(K(0, 2) >= -w && K(0, 2) <= 2 * w && K(1, 2) >= -h && K(1, 2) <= 2 * h,
             "calibration: " + name + " has its principal point more than one image size "
                 "outside the " + std::to_string(image_size.width) + "x" +
                 std::to_string(image_size.height) + " image");
  CheckInput(K(1, 0) == 0 && K(2, 0) == 0 && K(2, 1) == 0 && K(2, 2) == 1,
             "calibration: " + name + " is not an upper-triangular camera matrix with K(2,2) = 1");
}

void CheckDistortion(const cv::Vec<double, 5>& D, const std::string& name) {
  CheckFinite(D, name);
  for (int i = 0; i < 5; ++i) {
    CheckInput(std::abs(D[i]) <= kMaxDistortionCoefficient,
               "calibration: " + name + " has a coefficient above " +
                   std::to_string(static_cast<int>(kMaxDistortionCoefficient)) +
                   " in magnitude");
  }
}

}  // namespace

void StereoRig::Check() const {
  CheckInput(image_size.width > 0 && image_size.height > 0 && image_size.width <= kMaxImageSidePx &&
                 image_size.height <= kMaxImageSidePx,
             "calibration: image_width and image_height must be in 1.." +
                 std::to_string(kMaxImageSidePx));
  CheckCameraMatrix(K1, image_size, "K1");
  CheckCameraMatrix(K2, image_size, "K2");
  CheckDistortion(D1, "D1");
  CheckDistortion(D2, "D2");
  CheckFinite(R, "R");
  CheckFinite(T_mm, "T");
  const cv::Matx33d should_be_identity = R.t() * R;
  CheckInput(cv::norm(should_be_identity - cv::Matx33d::eye()) < 1e-6 && cv::determinant(R) > 0,
             "calibration: R is not a rotation matrix");
  CheckInput(BaselineMm() > 0, "calibration: T is zero (no baseline)");
}

double StereoRig::RotationAngleDeg() const {
  cv::Vec3d rvec;
  cv::Rodrigues(R, rvec);
  return cv::norm(rvec) * 180.0 / CV_PI;
}

cv::Vec3d StereoRig::RightCenterInLeftMm() const { return -(R.t() * T_mm); }

std::vector<cv::Point2d> ProjectToLeft(const StereoRig& rig,
                                       const std::vector<cv::Point3d>& points_in_left_mm) {
  std::vector<cv::Point2d> pixels;
  if (points_in_left_mm.empty()) return pixels;
  cv::projectPoints(points_in_left_mm, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), rig.K1, rig.D1,
                    pixels);
  return pixels;
}

std::vector<cv::Point2d> ProjectToRight(const StereoRig& rig,
                                        const std::vector<cv::Point3d>& points_in_left_mm) {
  std::vector<cv::Point2d> pixels;
  if (points_in_left_mm.empty()) return pixels;
  cv::Vec3d rvec;
  cv::Rodrigues(rig.R, rvec);
  cv::projectPoints(points_in_left_mm, rvec, rig.T_mm, rig.K2, rig.D2, pixels);
  return pixels;
}

cv::Rect2d BoundingBoxPx(const std::vector<cv::Point2d>& points_px) {
  CheckInput(!points_px.empty(), "BoundingBoxPx: no points");
  cv::Point2d low = points_px.front(), high = low;
  for (const cv::Point2d& p : points_px) {
    low = {std::min(low.x, p.x), std::min(low.y, p.y)};
    high = {std::max(high.x, p.x), std::max(high.y, p.y)};
  }
  return {low, high};
}

StereoRig PaperRig() {
  StereoRig rig;
  rig.image_size = cv::Size(1936, 1456);
  const double cx = (rig.image_size.width - 1) / 2.0;
  const double cy = (rig.image_size.height - 1) / 2.0;
  rig.K1 = cv::Matx33d(2788.27261, 0, cx, 0, 2788.50299, cy, 0, 0, 1);
  rig.K2 = cv::Matx33d(2806.12065, 0, cx, 0, 2805.90578, cy, 0, 0, 1);
  rig.D1 = cv::Vec<double, 5>(-0.05, 0.02, 0, 0, 0);
  rig.D2 = cv::Vec<double, 5>(-0.05, 0.02, 0, 0, 0);
  cv::Rodrigues(cv::Vec3d(-0.00459, -0.00033, 0.00418), rig.R);
  rig.T_mm = cv::Vec3d(-234.21569, 0.56396, 2.83945);
  return rig;
}

StereoRig SmallPaperRig(cv::Size image_size) {
  StereoRig rig = PaperRig();
  const double scale = static_cast<double>(image_size.width) / rig.image_size.width;
  rig.image_size = image_size;
  for (cv::Matx33d* K : {&rig.K1, &rig.K2}) {
    (*K)(0, 0) *= scale;
    (*K)(1, 1) *= scale;
    (*K)(0, 2) = (image_size.width - 1) / 2.0;
    (*K)(1, 2) = (image_size.height - 1) / 2.0;
  }
  return rig;
}

}  // namespace drogue
