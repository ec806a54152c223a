#include "drogue/pipeline/stage_one.h"

#include <gtest/gtest.h>

#include "drogue/training/detector_training.h"
#include "drogue/util/error.h"

namespace drogue {
namespace {

constexpr std::uint64_t kHeldOutSeed = 1000003;  // held-out renders (training/detector_training.h)
constexpr double kMinIou = 0.5;                  // a box "on" the drogue
// KCF's box is integer in the image reduced by resize_scale (<= 4): the size it keeps is
// the measured one to within one reduced pixel per side.
constexpr double kSizeTolerancePx = 8;

DetectorScene Scene() { return RenderDetectorScene({}, true, true, kHeldOutSeed, 0); }

TEST(StageOne, DetectsVerifiesAndTracksARenderedDrogue) {
  const DetectorScene scene = Scene();
  ASSERT_TRUE(scene.box_full_px);
  StageOne stage_one({});
  EXPECT_FALSE(stage_one.Track(scene.left_gray_full).box_full_px);  // nothing tracked yet
  const DetectStep detected = stage_one.Detect(scene.left_gray_full);
  ASSERT_FALSE(detected.candidates.empty()) << detected.message;
  const Candidate& best = detected.candidates.front();
  EXPECT_GE(IntersectionOverUnion(best.box_full_px, *scene.box_full_px), kMinIou);
  EXPECT_FALSE(best.weak) << "score " << best.score;
  EXPECT_LE(detected.candidates.size(), 3u);
  EXPECT_EQ(stage_one.Found(scene.left_gray_full, best.box_full_px, std::nullopt), "");
  EXPECT_TRUE(stage_one.tracking());
  const TrackStep tracked = stage_one.Track(scene.left_gray_full);
  ASSERT_TRUE(tracked.box_full_px) << tracked.message;
  EXPECT_GE(IntersectionOverUnion(*tracked.box_full_px, *scene.box_full_px), kMinIou);
  stage_one.Lost();
  EXPECT_FALSE(stage_one.tracking());
}

TEST(StageOne, TakesTheMeasuredOutlineAsTheTrackedSize) {
  const DetectorScene scene = Scene();
  ASSERT_TRUE(scene.box_full_px);
  const cv::Rect2d truth = *scene.box_full_px;
  StageOne stage_one({});
  // Start on a box 25% too small about the true center, as a detection at the wrong scale.
  const cv::Point2d center(truth.x + truth.width / 2, truth.y + truth.height / 2);
  const cv::Rect2d small(center.x - 0.375 * truth.width, center.y - 0.375 * truth.height,
                         0.75 * truth.width, 0.75 * truth.height);
  ASSERT_EQ(stage_one.Found(scene.left_gray_full, small, std::nullopt), "");
  ASSERT_EQ(stage_one.Found(scene.left_gray_full, small, truth), "");
  const TrackStep tracked = stage_one.Track(scene.left_gray_full);
  ASSERT_TRUE(tracked.box_full_px) << tracked.message;
  EXPECT_NEAR(tracked.box_full_px->width, truth.width, kSizeTolerancePx);
  EXPECT_NEAR(tracked.box_full_px->height, truth.height, kSizeTolerancePx);
}

TEST(StageOne, WeakCandidatesNeedAConfidentConfirmation) {
  const StageOneOptions options;
  StageOne stage_one(options);
  const Candidate strong{{0, 0, 100, 100}, 30, false};
  const Candidate weak{{0, 0, 100, 100}, 12, true};
  EXPECT_TRUE(stage_one.Verifies(strong, true, 0.1));
  EXPECT_FALSE(stage_one.Verifies(strong, false, 0.9));
  EXPECT_FALSE(stage_one.Verifies(weak, true, options.weak_min_confidence - 0.01));
  EXPECT_TRUE(stage_one.Verifies(weak, true, options.weak_min_confidence));
  EXPECT_FALSE(stage_one.Verifies(weak, false, 1.0));
}

TEST(StageOne, RejectsBadOptions) {
  StageOneOptions options;
  options.weak_min_confidence = 1.5;
  EXPECT_THROW(StageOne{options}, InputError);
  options = {};
  options.max_candidates = 0;
  EXPECT_THROW(StageOne{options}, InputError);
}

}  // namespace
}  // namespace drogue
