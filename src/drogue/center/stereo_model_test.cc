#include "drogue/center/stereo_model.h"

#include <gtest/gtest.h>

#include <cmath>

#include <opencv2/imgproc.hpp>

#include "drogue/center/circle_fit_3d.h"
#include "drogue/center/methods.h"
#include "drogue/sim/renderer.h"
#include "drogue/sim/scenario.h"
#include "drogue/sim/scenario_library.h"
#include "drogue/sim/sensor.h"
#include "drogue/util/error.h"

namespace drogue {
namespace {

// Noise-free renders: edge positions are exact to the anti-aliasing of the 4x4 supersampling
// and the bilinear rectification, well below these.
constexpr double kNoiseFreeTolerancePx = 0.03;
constexpr double kNoiseFreeTolerance3dMm = 0.3;
constexpr double kAxisToleranceDeg = 1.0;
// Far off axis, part of the outline meets a background as bright as the rim annulus: its
// edge vanishes there and nearby background edges bend the outline fit by a few degrees; a
// known limit of the axis, not of the center.
constexpr double kOffAxisAxisToleranceDeg = 5.0;
// The outline circle's edge points sit on the rim annulus' boundary with the background to
// the blur of the rectification, and its box's sides are extremes of the fitted circle's
// image (a fraction of a pixel); a background edge next to the outline can pull a side by
// more.
constexpr double kOutlineBoxTolerancePx = 1.0;
// The `paper` scenario's sensor (blur 0.5 px, read noise 1.5, shot noise 0.04): ~0.05 px of
// noise from ~150 edge points; the bound leaves 3 sigma.
constexpr double kNoisyTolerancePx = 0.15;

// Frames of the `realistic` scenario: their lit bores, defocus and noise leave up to about
// 0.3 px; a wrong blob's hole is pixels off.
constexpr double kRealisticTolerancePx = 0.4;

// A rendered frame, its ROI pair as the pipeline builds it, and the center input.
struct Frame {
  StereoRig rig = PaperRig();
  Rectification rect = ComputeRectification(rig);
  StereoFrame stereo;
  cv::Mat left, right;
  cv::Rect2d box_px;
  RoiPair roi;
  DepthMapResult depth;

  CenterInput Input() const { return {rig, rect, left, right, box_px, roi, depth}; }
};

// Renders the drogue at `rim_center_in_left_mm` (nullopt: background only) and builds the
// ROI pair of its box expanded by 10 px, the pipeline's compensation at this size; with the
// `paper` sensor if `noisy`. `box_if_none` is the box for a frame without a drogue.
Frame Render(const std::optional<DroguePose>& pose, bool noisy,
             const cv::Rect2d& box_if_none = {800, 560, 340, 340}) {
  Frame f;
  BackgroundOptions background;
  f.stereo = RenderStereo(RenderOptions{}, f.rig, DrogueModel{}, pose, MakeBackground(background));
  if (noisy) {
    f.left = ApplySensor(SensorOptions{}, f.stereo.left_radiance, Camera::kLeft, 7, 0);
    f.right = ApplySensor(SensorOptions{}, f.stereo.right_radiance, Camera::kRight, 7, 0);
  } else {
    f.left = f.stereo.left;
    f.right = f.stereo.right;
  }
  const cv::Rect2d box = pose ? f.stereo.box_left_px : box_if_none;
  f.box_px = cv::Rect2d(box.x - 10, box.y - 10, box.width + 20, box.height + 20);
  f.roi = MakeRoiPair(RoiPairOptions{}, f.rig, f.rect, f.left, f.right, f.box_px);
  return f;
}

// `f`'s images are its noise-free render's, its ROI pair that of `box_px` (raw left px).
void BuildRoi(Frame& f, const cv::Rect2d& box_px) {
  f.left = f.stereo.left;
  f.right = f.stereo.right;
  f.box_px = box_px;
  f.roi = MakeRoiPair(RoiPairOptions{}, f.rig, f.rect, f.left, f.right, f.box_px);
}

// stereo-model on `f` finds the coupling's center within `tolerance_px` of the truth.
void ExpectCenterWithin(const Frame& f, double tolerance_px) {
  ASSERT_TRUE(f.roi.success) << f.roi.message;
  const CenterResult r = StereoModelCenterEstimator(StereoModelOptions{}).Estimate(f.Input());
  ASSERT_TRUE(r.success) << r.message;
  EXPECT_NEAR(r.center_px.x, f.stereo.ground_truth->center_px.x, tolerance_px);
  EXPECT_NEAR(r.center_px.y, f.stereo.ground_truth->center_px.y, tolerance_px);
}

double AngleDeg(const cv::Vec3d& a, const cv::Vec3d& b) {
  return std::acos(std::clamp(a.dot(b) / (cv::norm(a) * cv::norm(b)), -1.0, 1.0)) * 180 / CV_PI;
}

void ExpectNoiseFreeAnswer(const Frame& f, double axis_tolerance_deg) {
  ASSERT_TRUE(f.roi.success) << f.roi.message;
  const CenterResult r = StereoModelCenterEstimator(StereoModelOptions{}).Estimate(f.Input());
  ASSERT_TRUE(r.success) << r.message;
  const GroundTruthRow& truth = *f.stereo.ground_truth;
  EXPECT_NEAR(r.center_px.x, truth.center_px.x, kNoiseFreeTolerancePx);
  EXPECT_NEAR(r.center_px.y, truth.center_px.y, kNoiseFreeTolerancePx);
  ASSERT_TRUE(r.center_in_left_mm && r.axis_in_left && r.sigma_px);
  EXPECT_LT(cv::norm(*r.center_in_left_mm - truth.center_in_left_mm), kNoiseFreeTolerance3dMm);
  EXPECT_LT(AngleDeg(*r.axis_in_left, truth.axis_in_left), axis_tolerance_deg);
  EXPECT_GT(r.confidence, 0.5);
  EXPECT_GT(*r.sigma_px, 0);
  EXPECT_LT(*r.sigma_px, kNoiseFreeTolerancePx);
}

TEST(StereoModelCenter, RecoversTheCouplingOfAFrontalNoiseFreeRender) {
  ExpectNoiseFreeAnswer(Render(FacingPose({0, 0, 2000}), false), kAxisToleranceDeg);
}

TEST(StereoModelCenter, RecoversTheCouplingFarOffAxisDespiteTheParallaxToTheRim) {
  ExpectNoiseFreeAnswer(Render(FacingPose({400, 0, 2000}), false), kOffAxisAxisToleranceDeg);
}

void ExpectOutlineBox(const Frame& f) {
  ASSERT_TRUE(f.roi.success) << f.roi.message;
  const CenterResult r = StereoModelCenterEstimator(StereoModelOptions{}).Estimate(f.Input());
  ASSERT_TRUE(r.success) << r.message;
  ASSERT_TRUE(r.outline_box_px);
  const cv::Rect2d& truth = f.stereo.box_left_px;  // sim ProjectDrogueBoxes
  EXPECT_NEAR(r.outline_box_px->x, truth.x, kOutlineBoxTolerancePx);
  EXPECT_NEAR(r.outline_box_px->y, truth.y, kOutlineBoxTolerancePx);
  EXPECT_NEAR(r.outline_box_px->br().x, truth.br().x, kOutlineBoxTolerancePx);
  EXPECT_NEAR(r.outline_box_px->br().y, truth.br().y, kOutlineBoxTolerancePx);
}

TEST(StereoModelCenter, MeasuresTheOutlineBoxOfAFrontalRender) {
  ExpectOutlineBox(Render(FacingPose({0, 0, 2000}), false));
}

TEST(StereoModelCenter, MeasuresTheOutlineBoxOfANoisyTiltedRender) {
  ExpectOutlineBox(Render(FacingPose({-150, 250, 1900}, 8, -5, 20), true));
}

// A predicted outline box (CenterInput::expected_outline_box_px) a few pixels off starts the
// outline search; one far off (an inner ring's size, or the background's) is not taken: the
// outline is searched as without one.
void ExpectOutlineBoxFromExpected(double scale, cv::Point2d shift_px) {
  Frame f = Render(FacingPose({-150, 250, 1900}, 8, -5, 20), true);
  const cv::Rect2d& truth = f.stereo.box_left_px;
  const cv::Point2d center = (truth.tl() + truth.br()) / 2 + shift_px;
  const cv::Size2d size = truth.size() * scale;
  CenterInput input = f.Input();
  input.expected_outline_box_px =
      cv::Rect2d(center - cv::Point2d(size.width, size.height) / 2, size);
  const CenterResult r = StereoModelCenterEstimator(StereoModelOptions{}).Estimate(input);
  ASSERT_TRUE(r.success) << r.message;
  ASSERT_TRUE(r.outline_box_px);
  EXPECT_NEAR(r.outline_box_px->x, truth.x, kOutlineBoxTolerancePx);
  EXPECT_NEAR(r.outline_box_px->y, truth.y, kOutlineBoxTolerancePx);
  EXPECT_NEAR(r.outline_box_px->br().x, truth.br().x, kOutlineBoxTolerancePx);
  EXPECT_NEAR(r.outline_box_px->br().y, truth.br().y, kOutlineBoxTolerancePx);
}

TEST(StereoModelCenter, MeasuresTheOutlineBoxFromAPredictedOneAFewPixelsOff) {
  ExpectOutlineBoxFromExpected(1.02, {3, -2});
}

TEST(StereoModelCenter, MeasuresTheOutlineBoxDespiteAPredictedOneFarOff) {
  ExpectOutlineBoxFromExpected(0.75, {0, 0});
  ExpectOutlineBoxFromExpected(1.3, {20, 0});
}

// Without the outline (its RMS bounds set below any fit), the axis is the hole's normal only
// when that is well determined, else none; the center is unaffected.
StereoModelOptions WithoutOutline(double max_hole_axis_sigma_deg) {
  StereoModelOptions options;
  options.max_outline_rms_px = 1e-9;
  options.max_outline_axis_rms_px = 1e-9;
  options.max_hole_axis_sigma_deg = max_hole_axis_sigma_deg;
  return options;
}

TEST(StereoModelCenter, ReportsNoAxisWithoutTheOutlineWhenTheHoleNormalIsUncertain) {
  const Frame f = Render(FacingPose({-150, 250, 1900}, 8, -5, 20), true);
  ASSERT_TRUE(f.roi.success) << f.roi.message;
  const CenterResult r = StereoModelCenterEstimator(WithoutOutline(1e-6)).Estimate(f.Input());
  ASSERT_TRUE(r.success) << r.message;
  EXPECT_FALSE(r.axis_in_left);
  EXPECT_FALSE(r.outline_box_px);
  EXPECT_NEAR(r.center_px.x, f.stereo.ground_truth->center_px.x, kNoisyTolerancePx);
  EXPECT_NEAR(r.center_px.y, f.stereo.ground_truth->center_px.y, kNoisyTolerancePx);
}

TEST(StereoModelCenter, FallsBackToAWellDeterminedHoleNormalForTheAxis) {
  // Noise-free: the hole's edge points fit the circle to ~0.01 px, so its normal's sigma is
  // far below the default bound and the normal is the true axis.
  const Frame f = Render(FacingPose({0, 0, 2000}, 10, 0, 0), false);
  ASSERT_TRUE(f.roi.success) << f.roi.message;
  const CenterResult r =
      StereoModelCenterEstimator(WithoutOutline(StereoModelOptions{}.max_hole_axis_sigma_deg))
          .Estimate(f.Input());
  ASSERT_TRUE(r.success) << r.message;
  ASSERT_TRUE(r.axis_in_left);
  EXPECT_LT(AngleDeg(*r.axis_in_left, f.stereo.ground_truth->axis_in_left), kAxisToleranceDeg);
}

TEST(StereoModelCenter, StaysWithinTheNoiseBoundOnANoisyTiltedRender) {
  const Frame f = Render(FacingPose({-150, 250, 1900}, 8, -5, 20), true);
  ASSERT_TRUE(f.roi.success) << f.roi.message;
  const CenterResult r = StereoModelCenterEstimator(StereoModelOptions{}).Estimate(f.Input());
  ASSERT_TRUE(r.success) << r.message;
  EXPECT_NEAR(r.center_px.x, f.stereo.ground_truth->center_px.x, kNoisyTolerancePx);
  EXPECT_NEAR(r.center_px.y, f.stereo.ground_truth->center_px.y, kNoisyTolerancePx);
  EXPECT_LT(*r.sigma_px, kNoisyTolerancePx);
}

TEST(StereoModelCenter, RecoversTheCouplingOfAMotionBlurredRender) {
  // 7 mm of sideways motion during the exposure (15 sub-frames), 10 px at 2 m: the hole's
  // sides become ramps with flat gradient peaks, where the peak's vertex lies 0.3 px off;
  // their half-maximum middles (StereoModelOptions::motion_blur_anisotropy) leave the
  // sub-frames' sampling, about 0.15 px.
  constexpr double kMotionBlurTolerancePx = 0.2;
  Frame f;
  std::vector<DroguePose> exposure;
  for (int k = 0; k < 15; ++k) exposure.push_back(FacingPose({7.0 * ((k + 0.5) / 15 - 0.5), 0, 2000}));
  f.stereo = RenderStereo(RenderOptions{}, f.rig, DrogueModel{}, FacingPose({0, 0, 2000}),
                          MakeBackground(BackgroundOptions{}), {}, {}, exposure);
  const cv::Rect2d& box = f.stereo.box_left_px;
  BuildRoi(f, cv::Rect2d(box.x - 10, box.y - 10, box.width + 20, box.height + 20));
  ExpectCenterWithin(f, kMotionBlurTolerancePx);
}

TEST(StereoModelCenter, RecoversTheCouplingOfAnUnderexposedPair) {
  // Both ROIs at a tenth of their gray levels (the hole's step ~20 levels, under the blob
  // and edge thresholds of a well-exposed image), the right one also lifted by 30: stretched
  // to the full range, the hole is found as at full exposure, to the 8-bit rounding of the
  // dimmed images (~0.05 px of the edges).
  constexpr double kUnderexposedTolerancePx = 0.1;
  Frame f = Render(FacingPose({0, 0, 2000}), false);
  ASSERT_TRUE(f.roi.success) << f.roi.message;
  f.roi.left.convertTo(f.roi.left, CV_8U, 0.1);
  f.roi.right.convertTo(f.roi.right, CV_8U, 0.1, 30);
  ExpectCenterWithin(f, kUnderexposedTolerancePx);
}

// stereo-model on frame `frame` of the `realistic` scenario (seed 1), in the ROI pair of
// `detector_box_px` with the pipeline's 10 px compensation, is within kRealisticTolerancePx.
void ExpectRealisticFrameWithinTolerance(int frame, const cv::Rect2d& detector_box_px) {
  Frame f;
  const Scenario scenario = MakeNamedScenario("realistic", 1);
  f.rig = scenario.rig;
  f.rect = ComputeRectification(f.rig);
  f.stereo = RenderScenarioFrame(scenario, frame);
  BuildRoi(f, cv::Rect2d(detector_box_px.x - 10, detector_box_px.y - 10,
                         detector_box_px.width + 20, detector_box_px.height + 20));
  ExpectCenterWithin(f, kRealisticTolerancePx);
}

TEST(StereoModelCenter, TakesTheAxisFromTheCircleBothImagesShow) {
  // Frame 21 of the `hard` scenario (seed 1), in the ROI of a detector box (drogue track):
  // the left ROI holds the canopy's faint outer edge, the right one only a dark band's edge
  // inside it. The left is searched again near the right's circle, and the axis comes from
  // that coaxial circle instead of the hole's normal (1.2 degrees off here).
  constexpr double kAxisToleranceDeg = 0.3;  // issue 12's axis line
  Frame f;
  const Scenario scenario = MakeNamedScenario("hard", 1);
  f.rig = scenario.rig;
  f.rect = ComputeRectification(f.rig);
  f.stereo = RenderScenarioFrame(scenario, 21);
  BuildRoi(f, cv::Rect2d(1304.2, 216.2, 359.2, 359.3));
  ASSERT_TRUE(f.roi.success) << f.roi.message;
  const CenterResult r = StereoModelCenterEstimator(StereoModelOptions{}).Estimate(f.Input());
  ASSERT_TRUE(r.success) << r.message;
  ASSERT_TRUE(r.axis_in_left && r.outline_box_px);
  EXPECT_LT(AngleDeg(*r.axis_in_left, f.stereo.ground_truth->axis_in_left), kAxisToleranceDeg);
}

TEST(StereoModelCenter, RecoversTheCouplingOfALitBoreBesideADarkSpot) {
  // Frame 8 of the `realistic` scenario (seed 1): the sun lights the lower part of the bore,
  // and by their first edges a small dark spot on the canopy scores above the hole, fails
  // the 3D fit, and the blobs are ranked again with the robust edge selection.
  // The detector's box of this frame (drogue track).
  ExpectRealisticFrameWithinTolerance(8, cv::Rect2d(688.56, 548.47, 259.51, 259.34));
}

// stereo-model on `f` with its right rectified ROI warped by `warp` (cv::warpAffine's
// forward map, borders replicated).
CenterResult EstimateWithRightRoiWarped(Frame f, const cv::Matx23d& warp) {
  cv::warpAffine(f.roi.right.clone(), f.roi.right, warp, f.roi.right.size(), cv::INTER_LINEAR,
                 cv::BORDER_REPLICATE);
  return StereoModelCenterEstimator(StereoModelOptions{}).Estimate(f.Input());
}

TEST(StereoModelCenter, ItsSigmaCoversAnErrorOnlyOneImageHas) {
  // The right rectified ROI moved down by 0.4 px, as a glint or a miscalibration would move
  // one image's edges: no 3D circle explains it, the center moves by about half of it, and
  // sigma_px takes it in: sqrt(3/8) 0.4 = 0.24 px (stereo_model.cc, SetCenter).
  const Frame f = Render(FacingPose({0, 0, 2000}), false);
  ASSERT_TRUE(f.roi.success) << f.roi.message;
  constexpr double kShiftPx = 0.4;
  const CenterResult r = EstimateWithRightRoiWarped(f, cv::Matx23d(1, 0, 0, 0, 1, kShiftPx));
  ASSERT_TRUE(r.success) << r.message;
  ASSERT_TRUE(r.sigma_px);
  const cv::Point2d error = r.center_px - f.stereo.ground_truth->center_px;
  EXPECT_NEAR(error.y, kShiftPx / 2, 0.1);
  EXPECT_NEAR(*r.sigma_px, std::sqrt(3.0 / 8) * kShiftPx, 0.05);
}

TEST(StereoModelCenter, AcceptsALitBoreTheTwoCamerasSeeDifferently) {
  // Frame 39 of the `realistic` scenario (seed 1): the sun lights the whole bore mid-gray,
  // differently in each camera, and the hole's circle lies 1.1-1.3 px from the right
  // image's ellipse; the center is still within the frame's lit bore, defocus and noise.
  ExpectRealisticFrameWithinTolerance(39, cv::Rect2d(908.10, 608.30, 259.51, 259.34));
}

TEST(StereoModelCenter, ReportsLostWhenTheImagesSeeDifferentEdges) {
  // The right rectified ROI stretched vertically by 20% about the hole's center there: its
  // hole's top and bottom lie 4 px beyond the left one's rows, as if the right camera saw
  // another edge there; no circle explains both images.
  const Frame f = Render(FacingPose({0, 0, 2000}), false);
  ASSERT_TRUE(f.roi.success) << f.roi.message;
  constexpr double kScale = 1.2;
  const cv::Vec3d center_rect_mm =
      f.rect.R1 * cv::Vec3d(f.stereo.ground_truth->center_in_left_mm);
  const double c_y = ProjectRectified(f.rect, {f.rect.baseline_mm, 0, 0}, center_rect_mm).y -
                     f.roi.right_roi_rect_px.y;
  const CenterResult r =
      EstimateWithRightRoiWarped(f, cv::Matx23d(1, 0, 0, 0, kScale, (1 - kScale) * c_y));
  EXPECT_FALSE(r.success);
}

TEST(StereoModelCenter, ReportsLostWithoutADrogue) {
  const Frame background = Render(std::nullopt, true);
  ASSERT_TRUE(background.roi.success) << background.roi.message;
  const CenterResult r =
      StereoModelCenterEstimator(StereoModelOptions{}).Estimate(background.Input());
  EXPECT_FALSE(r.success);
  EXPECT_FALSE(r.message.empty());

  Frame blank = background;
  blank.roi.left.setTo(128);
  blank.roi.right.setTo(128);
  const CenterResult b = StereoModelCenterEstimator(StereoModelOptions{}).Estimate(blank.Input());
  EXPECT_FALSE(b.success);
  EXPECT_FALSE(b.message.empty());
}

TEST(StereoModelCenter, IsRegisteredAsAMethodThatNeedsNoDepth) {
  const auto estimator = CreateCenterEstimator("stereo-model", CenterOptions{});
  EXPECT_FALSE(estimator->NeedsDepth());
}

TEST(StereoModelOptions, RejectsAnOutOfRangeField) {
  StereoModelOptions options;
  options.hole.num_rays = 3;
  EXPECT_THROW(options.Check(), InputError);
}

}  // namespace
}  // namespace drogue
