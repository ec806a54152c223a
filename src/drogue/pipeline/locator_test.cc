#include "drogue/pipeline/locator.h"

#include <gtest/gtest.h>

#include "drogue/sim/renderer.h"
#include "drogue/sim/sensor.h"
#include "drogue/util/error.h"

namespace drogue {
namespace {

// stereo-model's bound on a noisy render at 2 m (kNoisyTolerancePx of
// center/stereo_model_test.cc).
constexpr double kCenterTolerancePx = 0.15;

struct Scene {
  StereoRig rig = PaperRig();
  StereoFrame stereo;
  cv::Mat left, right;
};

// The drogue 2000 mm away (rim center), 100 mm left of and 60 mm below the left camera.
Scene Render() {
  Scene s;
  s.stereo = RenderStereo(RenderOptions{}, s.rig, DrogueModel{}, FacingPose({-100, 60, 2000}),
                          MakeBackground(BackgroundOptions{}));
  s.left = ApplySensor(SensorOptions{}, s.stereo.left_radiance, Camera::kLeft, 3, 0);
  s.right = ApplySensor(SensorOptions{}, s.stereo.right_radiance, Camera::kRight, 3, 0);
  return s;
}

TEST(Locator, NarrowsTheRightRoiToTheDepthHintAndFindsTheSameCenter) {
  const Scene s = Render();
  ASSERT_TRUE(s.stereo.ground_truth);
  const Locator locator(LocateOptions{}, s.rig);
  const cv::Rect2d& box = s.stereo.box_left_px;
  const LocateResult full = locator.Locate(s.left, s.right, box);
  const double depth_mm = s.stereo.ground_truth->center_in_left_mm.z;
  const LocateResult hinted = locator.Locate(s.left, s.right, box, {depth_mm});
  ASSERT_TRUE(full.success) << full.message;
  ASSERT_TRUE(hinted.success) << hinted.message;
  // 1000-4000 mm against 2120 / 1.25 .. 2120 * 1.25 mm: under half the disparity range.
  EXPECT_LT(hinted.roi.max_disparity_px - hinted.roi.min_disparity_px,
            0.5 * (full.roi.max_disparity_px - full.roi.min_disparity_px));
  EXPECT_LT(hinted.roi.right_roi_rect_px.width, full.roi.right_roi_rect_px.width);
  const cv::Point2d& truth = s.stereo.ground_truth->center_px;
  EXPECT_NEAR(hinted.center.center_px.x, truth.x, kCenterTolerancePx);
  EXPECT_NEAR(hinted.center.center_px.y, truth.y, kCenterTolerancePx);
}

TEST(Locator, AWrongDepthHintLosesTheFrameWithoutAGuess) {
  const Scene s = Render();
  const Locator locator(LocateOptions{}, s.rig);
  // The drogue is at ~2.1 m; a hint of 3.9 m searches 3.1-4 m only.
  const LocateResult located = locator.Locate(s.left, s.right, s.stereo.box_left_px, {3900.0});
  EXPECT_FALSE(located.success) << "center " << located.center.center_px;
  LocateOptions bad;
  bad.depth_hint_tolerance = 0;
  EXPECT_THROW(Locator locator_with_bad_options(bad, s.rig), InputError);
}

}  // namespace
}  // namespace drogue
