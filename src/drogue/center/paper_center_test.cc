#include "drogue/center/paper_center.h"

#include <gtest/gtest.h>

#include <cmath>

#include "drogue/center/methods.h"
#include "drogue/sim/renderer.h"
#include "drogue/sim/stage_truth.h"

namespace drogue {
namespace {

// Stage 3's edges are junctions of disparity lines fitted to thousands of dense matches of
// a noise-free render, each good to ~0.1 px of disparity (a tenth of a millimetre of wall
// depth per ~0.1 px along the midline); the wall's generator is straight in disparity on a
// midline through the axis and slightly bent on the ROI's midline off it. On the paper
// suite the edges are 1-2 px RMS with the sensor's noise; here, a pixel for the inner
// edges. The outer ones are looser: the rim's crease has texture on both sides, and the
// patches that straddle it see both surfaces and round the profile's corner.
constexpr double kInnerEdgeTolerancePx = 1.0;
constexpr double kOuterEdgeTolerancePx = 1.5;
// The midpoint of the inner edges: their errors on both sides are alike and cancel in part.
constexpr double kMidpointTolerancePx = 0.6;
// The 3D point from the left and right centers: 0.6 px of disparity is ~4 mm in depth at
// 2 m (Z^2 / (f B) = 6 mm per px).
constexpr double kMidpointTolerance3dMm = 4;

// The default drogue rendered noise-free facing the rig off its axis, its ROI pair, and
// sparse matches of the ROI (every 7th pixel on the drogue, with the exact disparity): what
// stage 1's ORB + GMS would give, without its outliers.
struct Scene {
  StereoRig rig = PaperRig();
  Rectification rect = ComputeRectification(rig);
  DrogueModel model;
  DroguePose pose = FacingPose({60, -30, 2000});
  StereoFrame stereo;
  RoiPair roi;
  DepthMapResult depth;

  CenterInput Input() const {
    return {rig, rect, stereo.left, stereo.right, stereo.box_left_px, roi, depth};
  }

  explicit Scene(const DrogueModel& drogue = {}) : model(drogue) {
    stereo = RenderStereo(RenderOptions{}, rig, model, pose, MakeBackground(BackgroundOptions{}));
    const cv::Rect2d& box = stereo.box_left_px;
    roi = MakeRoiPair(RoiPairOptions{}, rig, rect, stereo.left, stereo.right,
                      cv::Rect2d(box.x - 10, box.y - 10, box.width + 20, box.height + 20));
    std::vector<RectifiedMatch> matches;
    const cv::Rect& r = roi.left_roi_rect_px;
    for (int y = r.y; y < r.br().y; y += 7) {
      for (int x = r.x; x < r.br().x; x += 7) {
        const PixelTruth t = TruthAtRectifiedLeftPx(rect, model, pose, cv::Point2d(x, y));
        if (t.label == SurfaceLabel::kBackground || t.label == SurfaceLabel::kHole) continue;
        matches.push_back({{double(x), double(y)}, {x - t.disparity_px, double(y)}});
      }
    }
    depth = BuildDepthMap(DepthMapOptions{}, rect, r, cv::Mat(), matches);
  }

  CenterResult Run(const std::string& method) const {
    return CreateCenterEstimator(method, CenterOptions{})->Estimate(Input());
  }
};

void ExpectTrueEdges(const Scene& scene, const MidlineFit& line, MidlineAxis axis) {
  const cv::Point origin = scene.depth.origin_px;
  const cv::Size window = scene.roi.left.size();
  const double line_px = axis == MidlineAxis::kHorizontal ? origin.y + 0.5 * (window.height - 1)
                                                          : origin.x + 0.5 * (window.width - 1);
  const auto truth = TrueRingEdgesPx(scene.rect, scene.model, scene.pose, axis, line_px);
  ASSERT_TRUE(truth);
  const double from = axis == MidlineAxis::kHorizontal ? origin.x : origin.y;
  EXPECT_NEAR(line.edges_px.e1 + from, (*truth)[0], kOuterEdgeTolerancePx);
  EXPECT_NEAR(line.edges_px.e2 + from, (*truth)[1], kInnerEdgeTolerancePx);
  EXPECT_NEAR(line.edges_px.e3 + from, (*truth)[2], kInnerEdgeTolerancePx);
  EXPECT_NEAR(line.edges_px.e4 + from, (*truth)[3], kOuterEdgeTolerancePx);
}

TEST(PaperCenter, Stage3FindsTheTrueRingEdgesOnBothMidlines) {
  const Scene scene;
  ASSERT_TRUE(scene.depth.success) << scene.depth.message;
  const CenterResult r = scene.Run("paper");
  ASSERT_TRUE(r.success) << r.message;
  const auto& lines = std::get<PaperDiagnostics>(r.diagnostics);
  ExpectTrueEdges(scene, lines.horizontal, MidlineAxis::kHorizontal);
  ExpectTrueEdges(scene, lines.vertical, MidlineAxis::kVertical);
}

TEST(PaperCenter, MidpointOfTheInnerEdgesIsTheCenterInTwoAndThreeD) {
  const Scene scene;
  const CenterResult r = scene.Run("paper-midpoint");
  ASSERT_TRUE(r.success) << r.message;
  const GroundTruthRow& truth = *scene.stereo.ground_truth;
  EXPECT_NEAR(r.center_px.x, truth.center_px.x, kMidpointTolerancePx);
  EXPECT_NEAR(r.center_px.y, truth.center_px.y, kMidpointTolerancePx);
  ASSERT_TRUE(r.center_in_left_mm) << r.message;
  EXPECT_LT(cv::norm(*r.center_in_left_mm - truth.center_in_left_mm), kMidpointTolerance3dMm);
}

TEST(PaperCenter, FailsOnAFlatTargetThatHasNoRingCone) {
  DrogueModel flat;
  flat.depth_mm = 1;  // the funnel folded into the rim plane
  const Scene scene(flat);
  ASSERT_TRUE(scene.depth.success) << scene.depth.message;
  const CenterResult r = scene.Run("paper");
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.message.find("no ring cone"), std::string::npos) << r.message;
}

TEST(PaperCenter, FailsCleanlyWithoutADepthMap) {
  Scene scene;
  scene.depth = DepthMapResult{};
  const CenterResult r = scene.Run("paper");
  EXPECT_FALSE(r.success);
  EXPECT_FALSE(r.message.empty());
}

}  // namespace
}  // namespace drogue
