#include "drogue/pipeline/stage_one.h"

#include <gtest/gtest.h>

#include "drogue/sim/scenario.h"
#include "drogue/training/detector_training.h"
#include "drogue/util/error.h"

namespace drogue {
namespace {

constexpr std::uint64_t kHeldOutSeed = 1000003;  // held-out renders (training/detector_training.h)
constexpr double kMinIou = 0.5;                  // a box "on" the drogue
// KCF's box is integer in the image reduced by resize_scale (<= 4): the size it keeps is
// the measured one to within one reduced pixel per side.
constexpr double kSizeTolerancePx = 8;
// The prediction extrapolates measured centers (sigma_px about 0.05 px, depth about 1 mm
// at 2 m) of a motion that is constant in 3D, nearly so in the image (perspective).
constexpr double kPredictedDepthToleranceMm = 5;
constexpr double kPredictedCenterTolerancePx = 1;
// The compensation of a box about 300 px wide, both sides: resize_scale 2 x 5 px each.
constexpr double kCompensationPx = 2 * 2 * 5;

DetectorScene Scene() { return RenderDetectorScene({}, true, true, kHeldOutSeed, 0); }

// stereo-model's bound on a noisy render at 2 m (kNoisyTolerancePx of
// center/stereo_model_test.cc).
constexpr double kCenterTolerancePx = 0.15;

struct RenderedFrame {
  Dataset::Frame frame;
  GroundTruthRow truth;
};

// The frames of the paper's rig with the drogue facing it, its rim center at each of
// `rim_centers_mm` in turn (the simulator's default scene and sensor).
std::vector<RenderedFrame> RenderFacing(const std::vector<cv::Vec3d>& rim_centers_mm) {
  Scenario scenario;
  for (const cv::Vec3d& c : rim_centers_mm) {
    ScenarioFrame frame;
    frame.pose = FacingPose(c);
    scenario.frames.push_back(frame);
  }
  std::vector<RenderedFrame> out;
  for (int i = 0; i < static_cast<int>(rim_centers_mm.size()); ++i) {
    const StereoFrame stereo = RenderScenarioFrame(scenario, i);
    EXPECT_TRUE(stereo.ground_truth && stereo.inside_images);
    out.push_back({{i, stereo.left, stereo.right, "", {}, {}}, *stereo.ground_truth});
  }
  return out;
}

bool HasStage(const LocatedFrame& located, const std::string& stage) {
  for (const auto& entry : located.stage_one_ms) {
    if (entry.first == stage) return true;
  }
  return false;
}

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

TEST(StageOne, FollowsAConstantMotionByPredictionAndFallsBackToKcfAndDetection) {
  // The drogue moves 25 mm right and 10 mm nearer a frame (about 35 px in the image), then
  // jumps 300 mm up in frame 3, beyond the prediction and KCF's search window (frame 2
  // predicts frame 3 as if it had gone on).
  const std::vector<RenderedFrame> frames =
      RenderFacing({{-60, 0, 2030}, {-35, 0, 2020}, {-10, 0, 2010}, {15, -300, 2000}});
  const Locator locator(LocateOptions{}, PaperRig());
  StageOne stage_one({});
  std::vector<LocatedFrame> located;
  for (const RenderedFrame& f : frames) {
    located.push_back(stage_one.Locate(locator, f.frame));
    ASSERT_TRUE(located.back().located && located.back().located->success)
        << "frame " << f.frame.id << ": " << located.back().message;
    const CenterResult& center = located.back().located->center;
    EXPECT_NEAR(center.center_px.x, f.truth.center_px.x, kCenterTolerancePx) << f.frame.id;
    EXPECT_NEAR(center.center_px.y, f.truth.center_px.y, kCenterTolerancePx) << f.frame.id;
    // The next frame's prediction: none after one frame (no velocity yet), then the
    // measured motion continued.
    const std::optional<MotionPrediction> predicted = stage_one.Predict(f.frame.left.size());
    EXPECT_EQ(static_cast<bool>(predicted), f.frame.id == 1 || f.frame.id == 2) << f.frame.id;
    if (f.frame.id == 1 || f.frame.id == 2) {
      const cv::Point2d next =
          2 * f.truth.center_px - frames[f.frame.id - 1].truth.center_px;  // the motion continued
      EXPECT_NEAR(predicted->center_px.x, next.x, kPredictedCenterTolerancePx) << f.frame.id;
      EXPECT_NEAR(predicted->center_px.y, next.y, kPredictedCenterTolerancePx) << f.frame.id;
      EXPECT_NEAR(predicted->depth_mm, f.truth.center_in_left_mm.z - 10, kPredictedDepthToleranceMm);
      // The searched box: the predicted outline box with the compensation around it, and
      // at least frame 0's detected box (the box stages 2-3 started from) at the new depth.
      const cv::Rect2d search =
          stage_one.SearchBox(*predicted, locator.options().compensation, f.frame.left.size());
      const cv::Rect2d compensated = CompensateBox(
          locator.options().compensation, predicted->box_full_px,
          ResizeScale(predicted->box_full_px.width), f.frame.left.size());
      constexpr double kRoundingPx = 1e-9;  // the union and the clipping round
      EXPECT_LE(search.x, compensated.x + kRoundingPx) << f.frame.id;
      EXPECT_LE(search.y, compensated.y + kRoundingPx) << f.frame.id;
      EXPECT_GE(search.br().x, compensated.br().x - kRoundingPx) << f.frame.id;
      EXPECT_GE(search.br().y, compensated.br().y - kRoundingPx) << f.frame.id;
      const double scale = located[0].located->center.center_in_left_mm->z / predicted->depth_mm;
      EXPECT_GE(search.width,
                scale * (located[0].located->roi_box_raw_px.width - kCompensationPx) - kRoundingPx)
          << f.frame.id;
    }
  }
  // Frame 0 detects. Frame 1: no prediction yet, KCF tracks. Frame 2: the prediction is
  // confirmed, no KCF. Frame 3: neither the prediction nor KCF holds (the attempt on the
  // predicted box is a retry), detection finds the drogue again.
  EXPECT_TRUE(located[0].detector_ran);
  EXPECT_FALSE(HasStage(located[0], "track"));
  EXPECT_FALSE(HasStage(located[1], "retry"));
  EXPECT_TRUE(HasStage(located[1], "track"));
  EXPECT_FALSE(located[1].detector_ran);
  EXPECT_FALSE(HasStage(located[2], "retry"));
  EXPECT_FALSE(located[2].detector_ran);
  EXPECT_TRUE(HasStage(located[3], "retry"));
  EXPECT_TRUE(located[3].detector_ran);
}

TEST(StageOne, MeasuresTheOutlineAgainInAGrownBoxWhenTheBoxCutsIt) {
  Scenario scenario;
  scenario.frames.push_back({});
  scenario.frames.back().pose = FacingPose({0, 0, 2000});
  const StereoFrame stereo = RenderScenarioFrame(scenario, 0);
  const Dataset::Frame frame{0, stereo.left, stereo.right, "", {}, {}};
  const cv::Rect2d& outline = stereo.box_left_px;
  // A box 20% smaller than the outline about its center, as a detector's can be: with the
  // compensation its ROI ends inside the rim on every side, and no edge inside it is measured
  // as the outline.
  const cv::Point2d center(outline.x + outline.width / 2, outline.y + outline.height / 2);
  const cv::Rect2d small(center.x - 0.4 * outline.width, center.y - 0.4 * outline.height,
                         0.8 * outline.width, 0.8 * outline.height);
  const Locator locator(LocateOptions{}, scenario.rig);
  ASSERT_TRUE(locator.MeasuresOutline());

  StageOneOptions no_retry;
  no_retry.outline_retry_growth = 1;
  double retry_ms = 0;
  const LocateResult cut =
      StageOne(no_retry).LocateMeasuringOutline(locator, frame, small, {}, retry_ms);
  ASSERT_TRUE(cut.success) << cut.message;  // the hole is inside
  EXPECT_FALSE(cut.center.outline_box_px);
  EXPECT_EQ(retry_ms, 0);

  // Grown by 1.3, the box holds the outline.
  StageOneOptions retry;
  retry.outline_retry_growth = 1.3;
  const LocateResult grown =
      StageOne(retry).LocateMeasuringOutline(locator, frame, small, {}, retry_ms);
  ASSERT_TRUE(grown.success) << grown.message;
  ASSERT_TRUE(grown.center.outline_box_px);
  EXPECT_GT(retry_ms, 0);  // the first attempt's time
  // The outline box's tolerance of center/stereo_model_test.cc.
  constexpr double kOutlineBoxTolerancePx = 1.0;
  EXPECT_NEAR(grown.center.outline_box_px->x, outline.x, kOutlineBoxTolerancePx);
  EXPECT_NEAR(grown.center.outline_box_px->y, outline.y, kOutlineBoxTolerancePx);
  EXPECT_NEAR(grown.center.outline_box_px->br().x, outline.br().x, kOutlineBoxTolerancePx);
  EXPECT_NEAR(grown.center.outline_box_px->br().y, outline.br().y, kOutlineBoxTolerancePx);
  EXPECT_NEAR(grown.center.center_px.x, stereo.ground_truth->center_px.x, kCenterTolerancePx);
  EXPECT_NEAR(grown.center.center_px.y, stereo.ground_truth->center_px.y, kCenterTolerancePx);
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
  options = {};
  options.outline_retry_growth = 0.9;
  EXPECT_THROW(StageOne{options}, InputError);
}

}  // namespace
}  // namespace drogue
