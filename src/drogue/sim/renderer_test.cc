#include "drogue/sim/renderer.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "drogue/util/error.h"

namespace drogue {
namespace {

// The centroid of the hole's darkness against the projected coupling center, px. The image
// of a circle's center is not the center of its image ellipse: for the 30 mm hole at 2 m,
// seen up to ~10 deg off axis, the two differ by f (r/Z)^2 tan(angle) < 0.03 px; anti-aliasing
// on the 4x4 subpixel grid adds < 0.01 px.
constexpr double kHoleCentroidTolerancePx = 0.05;

DrogueModel UntexturedModel() {
  DrogueModel model;
  model.texture_contrast = 0;
  return model;
}

Background PlainBackground() {
  BackgroundOptions options;
  options.image = "";
  return MakeBackground(options);
}

// Darkness-weighted centroid of the hole in `radiance` near `guess`: weight 1 inside the
// hole, 0 on the (uniform, untextured) coupling face, fractional on anti-aliased edges.
cv::Point2d HoleCentroid(const cv::Mat& radiance, cv::Point2d guess, double hole_radius_px) {
  const double window = 1.6 * hole_radius_px;
  std::vector<float> ring;
  float hole_level = 255;
  for (int v = static_cast<int>(guess.y - window); v <= guess.y + window; ++v) {
    for (int u = static_cast<int>(guess.x - window); u <= guess.x + window; ++u) {
      const double r = std::hypot(u - guess.x, v - guess.y);
      const float value = radiance.at<float>(v, u);
      if (r > 1.3 * hole_radius_px && r < window) ring.push_back(value);
      if (r < window) hole_level = std::min(hole_level, value);
    }
  }
  std::nth_element(ring.begin(), ring.begin() + ring.size() / 2, ring.end());
  const float face_level = ring[ring.size() / 2];
  double sum = 0, su = 0, sv = 0;
  for (int v = static_cast<int>(guess.y - window); v <= guess.y + window; ++v) {
    for (int u = static_cast<int>(guess.x - window); u <= guess.x + window; ++u) {
      if (std::hypot(u - guess.x, v - guess.y) >= window) continue;
      const double w = std::clamp((face_level - radiance.at<float>(v, u)) / (face_level - hole_level), 0.0f, 1.0f);
      sum += w;
      su += w * u;
      sv += w * v;
    }
  }
  return {su / sum, sv / sum};
}

double HoleRadiusPx(const StereoRig& rig, const DrogueModel& model, const cv::Point3d& center) {
  return rig.K1(0, 0) * model.hole_diameter_mm / 2 / center.z;
}

TEST(UndistortPixel, InvertsProjectPointsAndAgreesWithUndistortPoints) {
  const StereoRig rig = PaperRig();
  std::vector<cv::Point2d> pixels;
  for (double v : {0.0, 0.3, 727.5, 1200.25, 1455.0}) {
    for (double u : {0.0, 0.7, 967.5, 1500.5, 1935.0}) pixels.emplace_back(u, v);
  }
  std::vector<cv::Point3d> rays;
  for (const cv::Point2d& p : pixels) {
    const cv::Vec2d xy = UndistortPixel(rig.K1, rig.D1, p);
    rays.emplace_back(xy[0], xy[1], 1);
  }
  std::vector<cv::Point2d> reprojected, opencv;
  cv::projectPoints(rays, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), rig.K1, rig.D1, reprojected);
  cv::undistortPoints(pixels, opencv, rig.K1, rig.D1, cv::noArray(), cv::noArray(),
                      cv::TermCriteria(cv::TermCriteria::COUNT, 50, 0));
  for (std::size_t i = 0; i < pixels.size(); ++i) {
    EXPECT_NEAR(cv::norm(reprojected[i] - pixels[i]), 0, 1e-9) << pixels[i];
    EXPECT_NEAR(rays[i].x, opencv[i].x, 1e-13) << pixels[i];
    EXPECT_NEAR(rays[i].y, opencv[i].y, 1e-13) << pixels[i];
  }
}

TEST(RenderStereo, FullSizeFrontalRenderPutsTheHoleOnTheProjectedCenter) {
  const StereoRig rig = PaperRig();
  const DrogueModel model = UntexturedModel();
  const StereoFrame frame = RenderStereo(RenderOptions{}, rig, model, FacingPose({0, 0, 2000}),
                                         PlainBackground());
  ASSERT_EQ(frame.left.size(), rig.image_size);
  ASSERT_EQ(frame.left.type(), CV_8UC1);
  ASSERT_TRUE(frame.ground_truth.has_value());
  EXPECT_TRUE(frame.inside_images);
  const GroundTruthRow& truth = *frame.ground_truth;
  // On the optical axis the coupling center projects onto the principal point.
  EXPECT_NEAR(truth.center_px.x, rig.K1(0, 2), 1e-9);
  EXPECT_NEAR(truth.center_px.y, rig.K1(1, 2), 1e-9);
  const double radius = HoleRadiusPx(rig, model, truth.center_in_left_mm);
  const cv::Point2d left = HoleCentroid(frame.left_radiance, truth.center_px, radius);
  RecordProperty("left_error_px", std::to_string(cv::norm(left - truth.center_px)));
  EXPECT_NEAR(left.x, truth.center_px.x, kHoleCentroidTolerancePx);
  EXPECT_NEAR(left.y, truth.center_px.y, kHoleCentroidTolerancePx);
  // The right camera sees the coupling 234 mm off its axis (about 6 deg).
  const cv::Point2d right_truth = ProjectToRight(rig, {truth.center_in_left_mm})[0];
  const cv::Point2d right = HoleCentroid(frame.right_radiance, right_truth, radius);
  RecordProperty("right_error_px", std::to_string(cv::norm(right - right_truth)));
  EXPECT_NEAR(right.x, right_truth.x, kHoleCentroidTolerancePx);
  EXPECT_NEAR(right.y, right_truth.y, kHoleCentroidTolerancePx);
  // The 8-bit images are the rounded radiance.
  cv::Mat rounded;
  frame.left_radiance.convertTo(rounded, CV_8U);
  EXPECT_EQ(cv::norm(rounded, frame.left, cv::NORM_INF), 0);
}

TEST(RenderStereo, OffCenterTiltedRenderPutsTheHoleOnTheProjectedCenter) {
  const StereoRig rig = SmallPaperRig({640, 480});
  const DrogueModel model = UntexturedModel();
  RenderOptions options;
  options.supersampling = 8;  // the hole is only ~14 px wide at this scale
  const StereoFrame frame = RenderStereo(options, rig, model, FacingPose({250, -180, 1900}, 8, -5),
                                         PlainBackground());
  ASSERT_TRUE(frame.ground_truth.has_value());
  const GroundTruthRow& truth = *frame.ground_truth;
  const double radius = HoleRadiusPx(rig, model, truth.center_in_left_mm);
  const cv::Point2d left = HoleCentroid(frame.left_radiance, truth.center_px, radius);
  RecordProperty("left_error_px", std::to_string(cv::norm(left - truth.center_px)));
  EXPECT_NEAR(left.x, truth.center_px.x, kHoleCentroidTolerancePx);
  EXPECT_NEAR(left.y, truth.center_px.y, kHoleCentroidTolerancePx);
  const cv::Point2d right_truth = ProjectToRight(rig, {truth.center_in_left_mm})[0];
  const cv::Point2d right = HoleCentroid(frame.right_radiance, right_truth, radius);
  RecordProperty("right_error_px", std::to_string(cv::norm(right - right_truth)));
  EXPECT_NEAR(right.x, right_truth.x, kHoleCentroidTolerancePx);
  EXPECT_NEAR(right.y, right_truth.y, kHoleCentroidTolerancePx);
}

TEST(RenderStereo, GroundTruthIsTheProjectionOfTheCouplingCenter) {
  const StereoRig rig = SmallPaperRig({640, 480});
  const DrogueModel model;
  const DroguePose pose = FacingPose({-120, 60, 2100}, -7, 4, 20);
  const StereoFrame frame = RenderStereo(RenderOptions{}, rig, model, pose, PlainBackground());
  ASSERT_TRUE(frame.ground_truth.has_value());
  const GroundTruthRow& truth = *frame.ground_truth;
  const cv::Vec3d expected =
      pose.rotation_left_from_drogue * cv::Vec3d(0, 0, model.depth_mm) + pose.rim_center_in_left_mm;
  EXPECT_NEAR(cv::norm(cv::Vec3d(truth.center_in_left_mm) - expected), 0, 1e-9);
  EXPECT_NEAR(cv::norm(truth.axis_in_left - pose.rotation_left_from_drogue.col(2)), 0, 1e-12);
  std::vector<cv::Point2d> projected;
  cv::projectPoints(std::vector<cv::Point3d>{truth.center_in_left_mm}, cv::Vec3d(0, 0, 0),
                    cv::Vec3d(0, 0, 0), rig.K1, rig.D1, projected);
  EXPECT_NEAR(truth.center_px.x, projected[0].x, 1e-3);
  EXPECT_NEAR(truth.center_px.y, projected[0].y, 1e-3);
}

TEST(RenderStereo, TriangulatingTheGroundTruthProjectionsRecoversTheCenter) {
  const StereoRig rig = PaperRig();
  for (const DroguePose& pose : {FacingPose({0, 0, 2000}), FacingPose({-300, 250, 1850}, 10, 5),
                                 FacingPose({350, -300, 3500})}) {
    const cv::Point3d center = CouplingCenterInLeftMm(DrogueModel{}, pose);
    const cv::Point2d left_px = ProjectToLeft(rig, {center})[0];
    const cv::Point2d right_px = ProjectToRight(rig, {center})[0];
    std::vector<cv::Point2d> left_n, right_n;
    cv::undistortPoints(std::vector<cv::Point2d>{left_px}, left_n, rig.K1, rig.D1, cv::noArray(),
                        cv::noArray(), cv::TermCriteria(cv::TermCriteria::COUNT, 20, 0));
    cv::undistortPoints(std::vector<cv::Point2d>{right_px}, right_n, rig.K2, rig.D2, cv::noArray(),
                        cv::noArray(), cv::TermCriteria(cv::TermCriteria::COUNT, 20, 0));
    cv::Matx34d P1 = cv::Matx34d::eye(), P2;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) P2(r, c) = rig.R(r, c);
      P2(r, 3) = rig.T_mm[r];
    }
    cv::Mat homogeneous;
    cv::triangulatePoints(P1, P2, cv::Mat(left_n).reshape(1, 2), cv::Mat(right_n).reshape(1, 2), homogeneous);
    homogeneous.convertTo(homogeneous, CV_64F);
    const cv::Point3d point(homogeneous.at<double>(0) / homogeneous.at<double>(3),
                            homogeneous.at<double>(1) / homogeneous.at<double>(3),
                            homogeneous.at<double>(2) / homogeneous.at<double>(3));
    EXPECT_NEAR(cv::norm(point - center), 0, 0.01) << center;
  }
}

TEST(RenderStereo, BoxBoundsWhereTheDrogueChangesTheImage) {
  const StereoRig rig = SmallPaperRig({640, 480});
  const DrogueModel model;
  // A uniform background, so that supersampling it changes nothing.
  Background background;
  background.texture = cv::Mat(8, 8, CV_32FC1, cv::Scalar(128));
  const DroguePose pose = FacingPose({100, 50, 2000}, 12, -6);
  const StereoFrame with = RenderStereo(RenderOptions{}, rig, model, pose, background);
  const StereoFrame without = RenderStereo(RenderOptions{}, rig, model, std::nullopt, background);
  EXPECT_FALSE(without.ground_truth.has_value());
  EXPECT_TRUE(without.box_left_px.empty());
  for (const auto& [a, b, box] : {std::tuple{with.left_radiance, without.left_radiance, with.box_left_px},
                                  {with.right_radiance, without.right_radiance, with.box_right_px}}) {
    cv::Mat changed;
    cv::compare(cv::abs(a - b), 0.5, changed, cv::CMP_GT);
    const cv::Rect bound = cv::boundingRect(changed);
    // Pixels that the outline passes through are partly covered, hence the 1 px slack.
    EXPECT_NEAR(bound.x, box.x, 1.0);
    EXPECT_NEAR(bound.y, box.y, 1.0);
    EXPECT_NEAR(bound.x + bound.width - 1, box.x + box.width, 1.0);
    EXPECT_NEAR(bound.y + bound.height - 1, box.y + box.height, 1.0);
  }
}

TEST(RenderStereo, DrogueBehindTheCameraRendersWithoutCrashing) {
  const StereoRig rig = SmallPaperRig({640, 480});
  const StereoFrame frame = RenderStereo(RenderOptions{}, rig, DrogueModel{}, FacingPose({0, 0, -50}),
                                         PlainBackground());
  EXPECT_FALSE(frame.inside_images);
  // The coupling center is 70 mm in front of the camera, on its axis: it has ground truth;
  // 300 mm further back it has none.
  EXPECT_TRUE(frame.ground_truth.has_value());
  EXPECT_FALSE(RenderStereo(RenderOptions{}, rig, DrogueModel{}, FacingPose({0, 0, -350}),
                            PlainBackground()).ground_truth.has_value());
  EXPECT_EQ(frame.left.size(), rig.image_size);
  EXPECT_FALSE(ProjectDrogueBoxes(rig, DrogueModel{}, FacingPose({0, 0, -50})).inside_images);
  EXPECT_FALSE(ProjectDrogueBoxes(rig, DrogueModel{}, FacingPose({900, 0, 2000})).inside_images);
}

// A facing pose whose rim center projects onto the left-image position `rim_px` at depth
// `distance_mm`.
DroguePose PoseWithRimAt(const StereoRig& rig, cv::Point2d rim_px, double distance_mm) {
  const cv::Vec2d xy = UndistortPixel(rig.K1, rig.D1, rim_px);
  return FacingPose({xy[0] * distance_mm, xy[1] * distance_mm, distance_mm});
}

TEST(RenderStereo, DroguePartlyOrWhollyOutsideHasGroundTruthOnlyWhenTheCenterIsInside) {
  // The drogue's outline is ~110 px wide at 2000 mm.
  const StereoRig rig = SmallPaperRig({640, 480});
  const DrogueModel model;
  const Background background = PlainBackground();
  const StereoFrame empty = RenderStereo(RenderOptions{}, rig, model, std::nullopt, background);
  // The rim center at u = 20: the coupling center (120 mm deeper) at u ~ 37, inside.
  const StereoFrame center_in =
      RenderStereo(RenderOptions{}, rig, model, PoseWithRimAt(rig, {20, 200}, 2000), background);
  EXPECT_FALSE(center_in.inside_images);
  ASSERT_TRUE(center_in.ground_truth.has_value());
  EXPECT_GT(center_in.ground_truth->center_px.x, 0);
  EXPECT_GT(cv::norm(center_in.left_radiance.col(0), empty.left_radiance.col(0), cv::NORM_INF), 50);
  // The rim center at u = -40: the coupling center at u ~ -20, outside; the drogue's right
  // part still shows.
  const StereoFrame center_out =
      RenderStereo(RenderOptions{}, rig, model, PoseWithRimAt(rig, {-40, 200}, 2000), background);
  EXPECT_FALSE(center_out.ground_truth.has_value());
  EXPECT_GT(cv::norm(center_out.left_radiance.colRange(0, 10), empty.left_radiance.colRange(0, 10),
                     cv::NORM_INF), 50);
  // Wholly outside (left of the left image, below the right one): the background alone.
  for (const cv::Point2d rim_px : {cv::Point2d(-200, 200), cv::Point2d(300, 700)}) {
    const StereoFrame outside =
        RenderStereo(RenderOptions{}, rig, model, PoseWithRimAt(rig, rim_px, 2000), background);
    EXPECT_FALSE(outside.ground_truth.has_value()) << rim_px;
    EXPECT_EQ(cv::norm(outside.left_radiance, empty.left_radiance, cv::NORM_INF), 0) << rim_px;
    EXPECT_EQ(cv::norm(outside.right_radiance, empty.right_radiance, cv::NORM_INF), 0) << rim_px;
  }
}

// The radiance the renderer should give to the probe where the ray through `pixel_px` of
// the left (else right) camera hits it, gray levels; nullopt if it misses.
std::optional<float> ProbeRadiance(const StereoRig& rig, bool left, const ProbeOptions& probe,
                                   const Lighting& lighting, cv::Point2d pixel_px) {
  const cv::Vec2d xy = UndistortPixel(left ? rig.K1 : rig.K2, left ? rig.D1 : rig.D2, pixel_px);
  const cv::Vec3d direction =
      cv::normalize((left ? cv::Matx33d::eye() : rig.R.t()) * cv::Vec3d(xy[0], xy[1], 1));
  const ProbeHit hit = IntersectProbe(
      probe, left ? cv::Vec3d(0, 0, 0) : rig.RightCenterInLeftMm(), direction);
  if (!hit.hit) return std::nullopt;
  const double cosine = hit.normal_in_left.dot(cv::normalize(lighting.direction_to_light_in_left));
  return static_cast<float>(255 * probe.albedo *
                            (lighting.ambient + lighting.directional * std::max(0.0, cosine)));
}

TEST(RenderStereo, ProbeOverTheDrogueHasTheProbesShadingAndLeavesTheGroundTruth) {
  // The probe's shading varies across a pixel; its mean differs from the central ray's by
  // well under a gray level.
  constexpr double kShadingToleranceGray = 1.0;
  const StereoRig rig = SmallPaperRig({640, 480});
  const DrogueModel model = UntexturedModel();
  const Background background = PlainBackground();
  const Lighting lighting;
  const DroguePose pose = FacingPose({100, 0, 2000});
  // From the lower right, out of view, towards the coupling center; the tip 200 mm short.
  const cv::Vec3d center = cv::Vec3d(CouplingCenterInLeftMm(model, pose));
  ProbeOptions probe;
  probe.enabled = true;
  probe.base_in_left_mm = {350, 450, 300};
  const cv::Vec3d toward = cv::normalize(center - probe.base_in_left_mm);
  probe.tip_in_left_mm = center - 200 * toward;
  const StereoFrame with = RenderStereo(RenderOptions{}, rig, model, pose, background, lighting, probe);
  const StereoFrame without = RenderStereo(RenderOptions{}, rig, model, pose, background, lighting);
  const StereoFrame empty = RenderStereo(RenderOptions{}, rig, model, std::nullopt, background, lighting);
  ASSERT_TRUE(with.ground_truth.has_value());
  ASSERT_TRUE(without.ground_truth.has_value());
  EXPECT_EQ(with.ground_truth->center_px, without.ground_truth->center_px);
  EXPECT_EQ(with.ground_truth->center_in_left_mm, without.ground_truth->center_in_left_mm);
  EXPECT_EQ(with.ground_truth->axis_in_left, without.ground_truth->axis_in_left);
  // A point on the probe's axis 60 mm behind the tip, over the funnel in both images.
  const cv::Point3d on_axis(probe.tip_in_left_mm - 60 * toward);
  for (const bool left : {true, false}) {
    const cv::Point2d p = (left ? ProjectToLeft(rig, {on_axis}) : ProjectToRight(rig, {on_axis}))[0];
    const cv::Point pixel(static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y)));
    const cv::Mat& image = left ? with.left_radiance : with.right_radiance;
    const cv::Mat& drogue_only = left ? without.left_radiance : without.right_radiance;
    const cv::Mat& background_only = left ? empty.left_radiance : empty.right_radiance;
    ASSERT_TRUE(cv::Rect(0, 0, image.cols, image.rows).contains(pixel)) << p;
    // The drogue is there without the probe ...
    EXPECT_GT(std::abs(drogue_only.at<float>(pixel) - background_only.at<float>(pixel)), 5) << p;
    // ... and the probe covers it, with its own shading.
    const std::optional<float> expected = ProbeRadiance(rig, left, probe, lighting, pixel);
    ASSERT_TRUE(expected.has_value()) << p;
    EXPECT_NEAR(image.at<float>(pixel), *expected, kShadingToleranceGray) << p;
    EXPECT_GT(std::abs(image.at<float>(pixel) - drogue_only.at<float>(pixel)), 5) << p;
  }
}

TEST(MakeBackground, MissingPhotoFallsBackToASeededProceduralTexture) {
  BackgroundOptions options;
  options.image = "no_such_photo.jpg";
  const Background a = MakeBackground(options);
  EXPECT_NE(a.message.find("not found"), std::string::npos) << a.message;
  EXPECT_EQ(a.texture.type(), CV_32FC1);
  EXPECT_EQ(cv::norm(a.texture, MakeBackground(options).texture, cv::NORM_INF), 0);
  options.seed = 2;
  EXPECT_GT(cv::norm(a.texture, MakeBackground(options).texture, cv::NORM_L1), 0);
}

TEST(MakeBackground, LoadsAnOpenCvSamplePhoto) {
  BackgroundOptions options;
  options.image = "building.jpg";
  const Background background = MakeBackground(options);
  ASSERT_EQ(background.message.find("not found"), std::string::npos) << background.message;
  EXPECT_EQ(background.texture.size(), cv::Size(868, 600));
}

TEST(RenderOptions, CheckRejectsBadValues) {
  RenderOptions options;
  options.supersampling = 0;
  EXPECT_THROW(options.Check(), InputError);
  Lighting lighting;
  lighting.direction_to_light_in_left = {0, 0, 0};
  EXPECT_THROW(lighting.Check(), InputError);
  BackgroundOptions background;
  background.mm_per_texel = 0;
  EXPECT_THROW(background.Check(), InputError);
  lighting = {};
  lighting.sun_angular_diameter_deg = 20;
  EXPECT_THROW(lighting.Check(), InputError);
  for (const auto& set : std::vector<std::function<void(BackgroundOptions&)>>{
           [](BackgroundOptions& o) { o.type = "clouds"; },
           [](BackgroundOptions& o) { o.cloud_cover = 1.5; },
           [](BackgroundOptions& o) { o.tanker_far_mm = o.tanker_near_mm; }}) {
    background = {};
    set(background);
    EXPECT_THROW(background.Check(), InputError);
  }
}


// A sky background from the horizon's to the zenith's gray level (no clouds).
BackgroundOptions Sky(double horizon_gray, double zenith_gray) {
  BackgroundOptions options;
  options.type = "sky";
  options.horizon_gray = horizon_gray;
  options.zenith_gray = zenith_gray;
  return options;
}

// A flat, uniformly dark sky (no sun disc): nothing of it competes with the drogue.
Background DarkSky() { return MakeBackground(Sky(20, 20)); }

TEST(RenderStereo, GlintOfAFlatMetalCouplingSitsWhereTheSunsMirrorDirectionMeetsTheCamera) {
  const StereoRig rig = SmallPaperRig({640, 480});
  DrogueModel model = UntexturedModel();
  model.coupling_specular = 1;
  model.coupling_roughness = 0.02;
  const DroguePose pose = FacingPose({0, 0, 2000});  // the face: the plane z = 2120, normal -z
  for (const cv::Vec3d& to_sun : {cv::Vec3d(0.01, 0.005, -1), cv::Vec3d(-0.008, 0.009, -1)}) {
    Lighting lighting;
    lighting.direction_to_light_in_left = to_sun;
    // A flat mirror facing the camera reflects the sun into it from the direction
    // (s_x, s_y, -s_z): the point 2120 / -s_z * (s_x, s_y, -s_z) of the face.
    const cv::Point3d mirror_point(2120 * to_sun[0] / -to_sun[2], 2120 * to_sun[1] / -to_sun[2], 2120);
    const cv::Point2d expected = ProjectToLeft(rig, {mirror_point})[0];
    const StereoFrame frame = RenderStereo({}, rig, model, pose, DarkSky(), lighting);
    cv::Point brightest;
    double peak = 0;
    cv::minMaxLoc(frame.left_radiance, nullptr, &peak, nullptr, &brightest);
    EXPECT_LT(cv::norm(cv::Point2d(brightest) - expected), 1.5) << to_sun;
    EXPECT_GT(peak, 1000);  // far above full scale: the sensor clips it
  }
  // The sun far from the mirror direction: no glint (the face's diffuse level only).
  Lighting oblique;
  oblique.direction_to_light_in_left = {0.5, 0, -1};
  const StereoFrame frame = RenderStereo({}, rig, model, pose, DarkSky(), oblique);
  double peak = 0;
  cv::minMaxLoc(frame.left_radiance, nullptr, &peak);
  EXPECT_LT(peak, 255);
}

TEST(RenderStereo, BevelledCouplingLipGlintsForASunFarOffTheAxis) {
  const StereoRig rig = SmallPaperRig({640, 480});
  DrogueModel model = UntexturedModel();
  model.coupling_specular = 1;
  model.coupling_roughness = 0.05;
  model.coupling_bevel_deg = 30;
  Lighting lighting;
  lighting.direction_to_light_in_left = {std::tan(30 * CV_PI / 180), 0, -1};  // 30 deg off
  const StereoFrame frame =
      RenderStereo({}, rig, model, FacingPose({0, 0, 2000}), DarkSky(), lighting);
  cv::Point brightest;
  double peak = 0;
  cv::minMaxLoc(frame.left_radiance, nullptr, &peak, nullptr, &brightest);
  EXPECT_GT(peak, 1000);
  // The lip's normal must tilt by half the 30 deg towards +x: tilt(r) = 30 (2 (r - 15) / 15
  // - 1) = 15 deg at r = 26.25 mm, on the +x side of the axis.
  const cv::Point2d expected = ProjectToLeft(rig, {cv::Point3d(26.25, 0, 2120)})[0];
  EXPECT_LT(cv::norm(cv::Point2d(brightest) - expected), 2) << brightest;
}

// The mean radiance of the left image within `fraction` of the hole's radius of its center.
double MeanInHole(const StereoFrame& frame, const StereoRig& rig, const DrogueModel& model,
                  double fraction) {
  const cv::Point2d c = frame.ground_truth->center_px;
  const double radius = fraction * HoleRadiusPx(rig, model, frame.ground_truth->center_in_left_mm);
  cv::Mat mask = cv::Mat::zeros(frame.left_radiance.size(), CV_8U);
  cv::circle(mask, cv::Point(cvRound(c.x), cvRound(c.y)), cvRound(radius), 255, cv::FILLED);
  return cv::mean(frame.left_radiance, mask)[0];
}

TEST(RenderStereo, SunDownTheBoreLightsItsBottomAndAnObliqueSunLeavesItDark) {
  const StereoRig rig = SmallPaperRig({640, 480});
  DrogueModel model = UntexturedModel();
  model.bore_depth_mm = 50;
  model.bore_albedo = 0.5;
  const DroguePose pose = FacingPose({0, 0, 2000});
  Lighting lighting;  // ambient 0.35, directional 0.75
  const double ambient_only = 255 * model.hole_albedo * lighting.ambient;
  const double lit = ambient_only + 255 * model.bore_albedo * lighting.directional;
  auto mean_for = [&](const cv::Vec3d& to_sun) {
    lighting.direction_to_light_in_left = to_sun;
    return MeanInHole(RenderStereo({}, rig, model, pose, DarkSky(), lighting), rig, model, 0.5);
  };
  // Straight down the bore: the bottom, seen through the inner half of the hole, is lit.
  EXPECT_NEAR(mean_for({0, 0, -1}), lit, 0.02 * lit);
  // 45 deg: the light reaches only the far wall's top (tan 45 * 50 mm > the 30 mm hole).
  EXPECT_NEAR(mean_for({1, 0, -1}), ambient_only, 0.5);
  // 20 deg: the sunlit part of the bottom is the hole shifted by 50 tan 20 = 18.2 mm, which
  // covers only the inner half's side away from the sun: partly lit.
  const double partly = mean_for({std::tan(20 * CV_PI / 180), 0, -1});
  EXPECT_GT(partly, ambient_only + 0.1 * (lit - ambient_only));
  EXPECT_LT(partly, ambient_only + 0.7 * (lit - ambient_only));
}

TEST(RenderStereo, SkyShowsTheSunDiscInItsDirectionInBothCamerasAndTheGradientElsewhere) {
  const StereoRig rig = SmallPaperRig({640, 480});
  const BackgroundOptions options = Sky(220, 160);
  Lighting lighting;
  lighting.direction_to_light_in_left = {0.1, -0.05, 1};  // ahead, a little up and right
  lighting.sun_angular_diameter_deg = 2;
  lighting.sun_gray = 3000;
  const StereoFrame frame =
      RenderStereo({}, rig, DrogueModel(), std::nullopt, MakeBackground(options), lighting);
  const cv::Point2d sun_left = ProjectToLeft(rig, {cv::Point3d(100, -50, 1000)})[0];
  const cv::Point2d sun_right = ProjectToRight(rig, {cv::Point3d(1e7 * 0.1, -1e7 * 0.05, 1e7)})[0];
  EXPECT_FLOAT_EQ(frame.left_radiance.at<float>(cvRound(sun_left.y), cvRound(sun_left.x)), 3000);
  EXPECT_FLOAT_EQ(frame.right_radiance.at<float>(cvRound(sun_right.y), cvRound(sun_right.x)), 3000);
  // 2 deg away from the sun (twice its diameter): the sky.
  const double two_deg_px = rig.K1(0, 0) * std::tan(2 * CV_PI / 180);
  EXPECT_LT(frame.left_radiance.at<float>(cvRound(sun_left.y), cvRound(sun_left.x - two_deg_px)), 221);
  // The center pixel looks at elevation 0: the horizon's gray level.
  EXPECT_NEAR(frame.left_radiance.at<float>(240, 320), 220, 0.5);
  // At the top row the elevation is atan(239.5 / f): the gradient's value there.
  const double elevation_deg = std::atan(239.5 / rig.K1(1, 1)) * 180 / CV_PI;
  EXPECT_NEAR(frame.left_radiance.at<float>(0, 320), 220 - 60 * elevation_deg / 30, 1.0);
}

TEST(RenderStereo, TankerUndersideLiesAtItsHeightAboveTheRigFromItsNearEdgeOn) {
  const StereoRig rig = SmallPaperRig({640, 480});
  BackgroundOptions options = Sky(225, 160);
  options.tanker_height_mm = 3000;
  options.tanker_near_mm = 15000;
  RenderOptions render;
  render.depth_maps = true;
  const StereoFrame frame =
      RenderStereo(render, rig, DrogueModel(), std::nullopt, MakeBackground(options));
  // The near edge (y = -3000 at z = 15000) is the row cy - f * 3000 / 15000; below it (up
  // to the far edge) the ray meets the plane at z = 3000 f / (cy - row).
  const double edge_row = rig.K1(1, 2) - rig.K1(1, 1) * 3000 / 15000;
  const int above = static_cast<int>(edge_row) - 3, below = static_cast<int>(edge_row) + 3;
  const double expected = (rig.K1(1, 2) - below) / (rig.K1(1, 1) * 3000);
  EXPECT_NEAR(frame.left_inverse_depth.at<float>(below, 320), expected, 0.01 * expected);
  EXPECT_EQ(frame.left_inverse_depth.at<float>(above, 320), 0);  // the sky: at infinity
  // Shaded by the ambient light only: far darker than the sky.
  EXPECT_LT(frame.left_radiance.at<float>(below, 320), 0.6 * frame.left_radiance.at<float>(above, 320));
}

}  // namespace
}  // namespace drogue
