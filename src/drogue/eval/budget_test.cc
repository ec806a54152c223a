#include "drogue/eval/budget.h"

#include <filesystem>

#include <gtest/gtest.h>

#include "drogue/eval/groundtruth_box.h"
#include "drogue/sim/scenario_library.h"

namespace drogue {
namespace {

// The midpoint of the true inner edges is the coupling's image (README, "Eq. 2 against the
// geometry") for a throat circle parallel to the image plane; the rectified camera is turned
// a few mrad from the left one, which leaves ~0.01 px.
constexpr double kMidpointOnTrueEdgesPx = 0.02;
constexpr double kShareSumTolerance = 1e-12;

TEST(StageBudget, ScoresARenderedFrameAgainstItsTruth) {
  const Scenario scenario = MakeNamedScenario("smoke");
  const std::string dir = (std::filesystem::temp_directory_path() / "drogue_budget_test").string();
  std::filesystem::remove_all(dir);
  {
    DatasetWriter writer(dir, scenario.rig);
    const StereoFrame frame = RenderScenarioFrame(scenario, 0);
    writer.Add(0, frame.left, frame.right, frame.ground_truth);
    writer.Finish();
  }
  const Dataset dataset = Dataset::Open(dir);
  ASSERT_EQ(dataset.ground_truth().size(), 1u);
  FrameResult result;
  result.frame = 0;
  result.method = "paper-midpoint";
  result.box_px = GroundTruthBox(dataset.rig(), dataset.ground_truth()[0]);
  FrameResult other = result;
  other.method = "stereo-model";  // not of the paper family: no budget row
  const std::vector<StageBudget> budget =
      ComputeStageBudget(scenario, dataset, {result, other}, {"paper-midpoint", "stereo-model"});
  ASSERT_EQ(budget.size(), 1u);
  const StageBudget& b = budget[0];
  EXPECT_EQ(b.method, "paper-midpoint");
  EXPECT_EQ(b.frames, 1);
  EXPECT_GT(b.points_per_frame, 0);
  ASSERT_TRUE(b.inlier_rate.has_value());
  EXPECT_GT(*b.inlier_rate, 0.5);  // most matches of a clean render are right
  double share_sum = 0;
  for (double share : b.label_share) share_sum += share;
  EXPECT_NEAR(share_sum, 1, kShareSumTolerance);
  EXPECT_EQ(b.label_share[static_cast<int>(SurfaceLabel::kHole)], 0);  // the hole is dark
  ASSERT_TRUE(b.eq2_true_edges.horizontal_px && b.eq2_true_edges.vertical_px);
  EXPECT_LT(*b.eq2_true_edges.horizontal_px, kMidpointOnTrueEdgesPx);
  EXPECT_LT(*b.eq2_true_edges.vertical_px, kMidpointOnTrueEdgesPx);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace drogue
