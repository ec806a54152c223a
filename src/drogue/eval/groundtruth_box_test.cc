#include "drogue/eval/groundtruth_box.h"

#include <filesystem>
#include <unistd.h>

#include <gtest/gtest.h>

#include "drogue/sim/renderer.h"
#include "drogue/sim/sensor.h"

namespace drogue {
namespace {

// The box's edges are whole pixels around the outline's extreme ones: each is at most one
// pixel out (floor, ceil) plus the extreme pixel itself.
constexpr double kEdgeTolerancePx = 2;

// The simulator's drogue at 2 m, yawed and pitched so that its outline is an ellipse.
const DroguePose kPose = FacingPose({-100, 60, 2000}, 10, -8);

TEST(GroundTruthBox, BoundsTheProjectedOutlineOfTheDrogue) {
  const StereoRig rig = PaperRig();
  const DrogueModel model;
  const StereoFrame stereo = RenderStereo(RenderOptions{}, rig, model, kPose,
                                          MakeBackground(BackgroundOptions{}));
  ASSERT_TRUE(stereo.ground_truth);
  const cv::Rect2d box = GroundTruthBox(rig, *stereo.ground_truth, 2 * model.OuterRadiusMm(),
                                        model.depth_mm);
  const cv::Rect2d outline = ProjectDrogueBoxes(rig, model, kPose).left_px;
  EXPECT_LE(box.x, outline.x);
  EXPECT_LE(box.y, outline.y);
  EXPECT_GE(box.br().x, outline.br().x);
  EXPECT_GE(box.br().y, outline.br().y);
  EXPECT_NEAR(box.x, outline.x, kEdgeTolerancePx);
  EXPECT_NEAR(box.y, outline.y, kEdgeTolerancePx);
  EXPECT_NEAR(box.br().x, outline.br().x, kEdgeTolerancePx);
  EXPECT_NEAR(box.br().y, outline.br().y, kEdgeTolerancePx);
}

TEST(GroundTruthBoxSource, LocatesInTheGroundTruthBoxAndLosesFramesWithoutTruth) {
  const StereoRig rig = PaperRig();
  const StereoFrame stereo =
      RenderStereo(RenderOptions{}, rig, DrogueModel{}, kPose, MakeBackground(BackgroundOptions{}));
  ASSERT_TRUE(stereo.ground_truth);
  const cv::Mat left = ApplySensor(SensorOptions{}, stereo.left_radiance, Camera::kLeft, 3, 0);
  const cv::Mat right = ApplySensor(SensorOptions{}, stereo.right_radiance, Camera::kRight, 3, 0);
  const std::string dir = (std::filesystem::temp_directory_path() /
                           ("drogue_groundtruth_box_test_" + std::to_string(getpid()))).string();
  {
    DatasetWriter writer(dir, rig);
    writer.Add(0, left, right, stereo.ground_truth);
    writer.Add(1, left, right, std::nullopt);
    writer.Finish();
  }
  const Dataset dataset = Dataset::Open(dir);
  const Locator locator(LocateOptions{}, rig);
  GroundTruthBoxSource boxes(dataset);

  const LocatedFrame with_truth = boxes.Locate(locator, dataset.Load(0));
  ASSERT_TRUE(with_truth.located);
  EXPECT_TRUE(with_truth.located->success) << with_truth.located->message;
  EXPECT_EQ(with_truth.message, "");
  EXPECT_FALSE(with_truth.detector_ran);
  EXPECT_TRUE(with_truth.stage_one_ms.empty());

  const LocatedFrame without = boxes.Locate(locator, dataset.Load(1));
  EXPECT_FALSE(without.located);
  EXPECT_EQ(without.message, "frame 1: no ground truth for the box");
  const FrameResult lost = ToFrameResult(locator, 1, without);
  EXPECT_FALSE(lost.ok);
  EXPECT_EQ(lost.message, "frame 1: no ground truth for the box");
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace drogue
