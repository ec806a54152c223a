// The calibrated stereo rig, and the conventions every module of drogue follows.
//
// Conventions (stated here once):
// - Pixels: OpenCV's convention; integer coordinates are pixel centers, (0,0) is the center
//   of the upper-left pixel, u to the right, v down. "raw" pixels are those of the distorted
//   image as the camera delivers it.
// - Units: millimetres for every length in 3D.
// - Frames: the left camera frame is the reference (x right, y down, z forward along the
//   optical axis). A point in the right camera frame is X_right = R * X_left + T.
// - Lens model: OpenCV's plumb-bob distortion (k1, k2, p1, p2, k3).
#pragma once

#include <vector>

#include <opencv2/core.hpp>

namespace drogue {

// Physical limits of StereoRig::Check(): image sides 1..kMaxImageSidePx; focal lengths
// in (0, kMaxFocalLengthPx]; each principal point coordinate within one image size outside
// the image (-width..2*width, -height..2*height); every distortion coefficient at most
// kMaxDistortionCoefficient in magnitude.
constexpr int kMaxImageSidePx = 100000;
constexpr double kMaxFocalLengthPx = 1e6;
constexpr double kMaxDistortionCoefficient = 1e3;

struct StereoRig {
  cv::Size image_size;           // of both cameras, pixels
  cv::Matx33d K1 = cv::Matx33d::eye();  // left camera matrix, pixels
  cv::Vec<double, 5> D1 = {};    // left distortion k1 k2 p1 p2 k3
  cv::Matx33d K2 = cv::Matx33d::eye();  // right camera matrix, pixels
  cv::Vec<double, 5> D2 = {};    // right distortion k1 k2 p1 p2 k3
  cv::Matx33d R = cv::Matx33d::eye();   // rotation right_from_left
  cv::Vec3d T_mm = {};           // translation right_from_left, mm

  // Throws InputError naming the field when the rig is not usable: non-finite values, R not
  // a rotation, zero baseline, or a value outside the physical limits below, which every
  // real camera meets (so that a typo is refused instead of losing every frame).
  void Check() const;

  double BaselineMm() const { return cv::norm(T_mm); }
  // Angle of R, degrees.
  double RotationAngleDeg() const;
  // Position of the right camera's center in the left frame, mm (= -R^T T).
  cv::Vec3d RightCenterInLeftMm() const;
};

// Raw (distorted) pixel coordinates of points given in the left camera frame, mm, in the
// left and the right image; both through cv::projectPoints.
std::vector<cv::Point2d> ProjectToLeft(const StereoRig& rig,
                                       const std::vector<cv::Point3d>& points_in_left_mm);
std::vector<cv::Point2d> ProjectToRight(const StereoRig& rig,
                                        const std::vector<cv::Point3d>& points_in_left_mm);

// The smallest box containing the points (x, y the least coordinates; width, height the
// extents), in their pixels. Needs at least one point.
cv::Rect2d BoundingBoxPx(const std::vector<cv::Point2d>& points_px);

// The default rig, from the figures printed in the paper (section 3.1): the GT1920 pair,
// 1936x1456, fc_left = [2788.27261 2788.50299], fc_right = [2806.12065 2805.90578],
// om = [-0.00459 -0.00033 0.00418] (Rodrigues), T = [-234.21569 0.56396 2.83945] mm.
// The paper gives no principal point and no distortion; we assume the principal point at
// the image center ((w-1)/2, (h-1)/2) and mild barrel distortion k1 = -0.05, k2 = 0.02
// for both cameras, so that the distortion code is exercised.
StereoRig PaperRig();

// PaperRig() for images of `image_size` (small renders for tests): focal lengths scaled by
// image_size.width / 1936, principal points at the new image center; the same distortion
// and extrinsics, so nearly the same field of view.
StereoRig SmallPaperRig(cv::Size image_size);

}  // namespace drogue
