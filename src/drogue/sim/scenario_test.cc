#include "drogue/sim/scenario.h"

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>

#include "drogue/camera/calibration_io.h"
#include "drogue/dataset/dataset.h"
#include "drogue/sim/scenario_library.h"
#include "drogue/util/error.h"

namespace drogue {
namespace {

namespace fs = std::filesystem;

fs::path TempDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("drogue_scenario_test_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(MakeNamedScenario, PaperLikeIsThePaperSuiteWithATexturedWall) {
  const Scenario paper = MakeNamedScenario("paper");
  const Scenario paper_like = MakeNamedScenario("paper-like");
  EXPECT_EQ(paper.model.wall_texture_albedo, 0);
  EXPECT_EQ(paper_like.model.wall_texture_albedo, kPaperLikeWallTextureAlbedo);
  ASSERT_EQ(paper_like.frames.size(), paper.frames.size());
  for (std::size_t i = 0; i < paper.frames.size(); ++i) {
    EXPECT_EQ(cv::Vec3d(paper_like.frames[i].pose.rim_center_in_left_mm),
              cv::Vec3d(paper.frames[i].pose.rim_center_in_left_mm));
  }
}

TEST(MakeNamedScenario, EveryNamedScenarioButEnterLeaveKeepsTheDrogueInsideBothImages) {
  const std::map<std::string, std::size_t> sizes = {
      {"smoke", 2},    {"paper", 100},   {"paper-horizontal", 33}, {"paper-vertical", 33},
      {"paper-like", 100},
      {"offsets", 9},  {"hard", 40},     {"sequence", 30},         {"negatives", 20},
      {"enter-leave", 74}, {"fast", 40}, {"scale", 40},            {"attitude", 40},
      {"occlusion", 30}, {"paper-like", 100},
      {"glare", 40}, {"backlit", 40}, {"motion-blur", 40}, {"exposure", 40},
      {"compressed", 40}, {"realistic", 60}};
  ASSERT_EQ(NamedScenarioNames().size(), sizes.size());
  for (const std::string& name : NamedScenarioNames()) {
    const Scenario s = MakeNamedScenario(name, 3);
    EXPECT_EQ(s.frames.size(), sizes.at(name)) << name;
    if (name == "enter-leave") continue;
    for (const ScenarioFrame& f : s.frames) {
      if (!f.drogue_visible) continue;
      EXPECT_TRUE(ProjectDrogueBoxes(s.rig, s.model, f.pose).inside_images) << name;
    }
  }
}

// The coupling center's raw left-image position in frame `i`, px.
cv::Point2d CenterPx(const Scenario& s, int i) {
  return ProjectToLeft(s.rig, {CouplingCenterInLeftMm(s.model, s.frames[i].pose)})[0];
}

// Whether frame `i` has ground truth: the rule of renderer.h.
bool HasGroundTruth(const Scenario& s, int i) {
  const cv::Point2d c = CenterPx(s, i);
  return CouplingCenterInLeftMm(s.model, s.frames[i].pose).z > 1 && c.x >= 0 && c.y >= 0 &&
         c.x <= s.rig.image_size.width - 1 && c.y <= s.rig.image_size.height - 1;
}

// The coupling center's motion between consecutive frames that both have ground truth, px.
std::vector<double> MotionPx(const Scenario& s) {
  std::vector<double> motion;
  for (int i = 1; i < static_cast<int>(s.frames.size()); ++i) {
    if (HasGroundTruth(s, i - 1) && HasGroundTruth(s, i)) {
      motion.push_back(cv::norm(CenterPx(s, i) - CenterPx(s, i - 1)));
    }
  }
  return motion;
}

// Prints (ctest -V) and returns min, median, max of `values`.
std::array<double, 3> Summary(const std::string& what, std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const std::array<double, 3> summary = {values.front(), values[values.size() / 2], values.back()};
  std::printf("%s: min %.1f, median %.1f, max %.1f (%zu values)\n", what.c_str(), summary[0],
              summary[1], summary[2], values.size());
  return summary;
}

TEST(MakeNamedScenario, StageOneScenariosAreDeterministicAndIndependentOfTheSeed) {
  for (const char* name : {"enter-leave", "fast", "scale", "attitude", "occlusion"}) {
    const Scenario a = MakeNamedScenario(name, 3), again = MakeNamedScenario(name, 3);
    const Scenario other = MakeNamedScenario(name, 4);
    ASSERT_EQ(a.frames.size(), again.frames.size()) << name;
    ASSERT_EQ(a.frames.size(), other.frames.size()) << name;
    for (std::size_t i = 0; i < a.frames.size(); ++i) {
      for (const Scenario* b : {&again, &other}) {
        EXPECT_EQ(a.frames[i].pose.rim_center_in_left_mm, b->frames[i].pose.rim_center_in_left_mm);
        EXPECT_EQ(a.frames[i].pose.rotation_left_from_drogue, b->frames[i].pose.rotation_left_from_drogue);
        EXPECT_EQ(a.frames[i].probe.tip_in_left_mm, b->frames[i].probe.tip_in_left_mm);
      }
    }
  }
}

TEST(MakeNamedScenario, EnterLeaveLeavesAndReentersTheViewAt25To40PxPerFrame) {
  const Scenario s = MakeNamedScenario("enter-leave");
  const int n = static_cast<int>(s.frames.size());
  const cv::Rect2d image(0, 0, s.rig.image_size.width - 1, s.rig.image_size.height - 1);
  std::string classes;  // per frame: '-' wholly out of the left image, 'p' partly, 'i' inside
  for (int i = 0; i < n; ++i) {
    const cv::Rect2d box = ProjectDrogueBoxes(s.rig, s.model, s.frames[i].pose).left_px;
    const bool inside = (box & image).area() == box.area();
    classes += (box & image).empty() ? '-' : inside ? 'i' : 'p';
    EXPECT_NEAR(s.frames[i].pose.rim_center_in_left_mm[2], 2500, 1e-9);
  }
  std::printf("enter-leave frames: %s\n", classes.c_str());  // aligned with the next line
  // Out of view at the start, partly in, inside, partly out, out of view, back in.
  EXPECT_EQ(classes.substr(0, 2), "--");
  EXPECT_EQ(classes.substr(n - 3), "iii");
  const std::size_t gap = classes.find("-", 2);
  ASSERT_NE(gap, std::string::npos);
  EXPECT_NE(classes.substr(2, gap - 2).find('i'), std::string::npos);
  EXPECT_GE(classes.find_first_not_of('-', gap) - gap, 4u);
  int without_truth = 0;
  std::string truth;  // per frame: 't' with ground truth, '.' without
  for (int i = 0; i < n; ++i) {
    without_truth += !HasGroundTruth(s, i);
    truth += HasGroundTruth(s, i) ? 't' : '.';
  }
  std::printf("ground truth:       %s (%d of %d frames without)\n", truth.c_str(), without_truth, n);
  EXPECT_GE(without_truth, 10);
  const std::array<double, 3> motion = Summary("enter-leave motion px/frame", MotionPx(s));
  EXPECT_GE(motion[0], 25);
  EXPECT_LE(motion[2], 40);
}

TEST(RenderScenarioFrame, EnterLeaveWritesGroundTruthRowsOnlyForCentersInsideTheImage) {
  const Scenario s = MakeNamedScenario("enter-leave", 1, SmallPaperRig({320, 240}));
  const fs::path dir = TempDir("enter_leave");
  int with_truth = 0, without_truth = 0;
  {
    DatasetWriter writer(dir.string(), s.rig);
    for (int i = 0; i < static_cast<int>(s.frames.size()); i += 3) {
      const StereoFrame frame = RenderScenarioFrame(s, i);
      EXPECT_EQ(frame.ground_truth.has_value(), HasGroundTruth(s, i)) << i;
      ++(frame.ground_truth ? with_truth : without_truth);
      writer.Add(i, frame.left, frame.right, frame.ground_truth);
    }
    writer.Finish();
  }
  EXPECT_GT(with_truth, 10);
  EXPECT_GE(without_truth, 3);
  const std::vector<GroundTruthRow> rows = ReadGroundTruth((dir / "groundtruth.csv").string());
  EXPECT_EQ(static_cast<int>(rows.size()), with_truth);
  for (const GroundTruthRow& row : rows) {
    EXPECT_GE(row.center_px.x, 0);
    EXPECT_GE(row.center_px.y, 0);
    EXPECT_LE(row.center_px.x, s.rig.image_size.width - 1);
    EXPECT_LE(row.center_px.y, s.rig.image_size.height - 1);
  }
}

TEST(MakeNamedScenario, FastMovesTensOfPixelsPerFrameWithSmallAttitudeChanges) {
  const Scenario s = MakeNamedScenario("fast");
  const std::array<double, 3> motion = Summary("fast motion px/frame", MotionPx(s));
  EXPECT_GE(motion[0], 25);
  EXPECT_GE(motion[2], 50);
  EXPECT_LE(motion[2], 60);
  for (const ScenarioFrame& f : s.frames) {
    EXPECT_LT(std::acos(AxisInLeft(f.pose)[2]) * 180 / CV_PI, 5.5);
  }
}

TEST(MakeNamedScenario, ScaleApproachesFrom4000To1500MmAndBacksOut) {
  const Scenario s = MakeNamedScenario("scale");
  std::vector<double> distances, growth;
  for (std::size_t i = 0; i < s.frames.size(); ++i) {
    distances.push_back(s.frames[i].pose.rim_center_in_left_mm[2]);
    if (i > 0) growth.push_back(100 * std::abs(distances[i - 1] / distances[i] - 1));
  }
  EXPECT_NEAR(distances.front(), 4000, 1e-9);
  EXPECT_NEAR(*std::min_element(distances.begin(), distances.end()), 1500, 1e-9);
  EXPECT_NEAR(distances.back(), 2000, 1e-9);
  const std::array<double, 3> change = Summary("scale: image size change %/frame", growth);
  EXPECT_LE(change[2], 3.5);
  Summary("scale motion px/frame", MotionPx(s));
}

TEST(MakeNamedScenario, AttitudeSwingsYawAndPitchUpTo15Degrees) {
  const Scenario s = MakeNamedScenario("attitude");
  double max_yaw = 0, max_pitch = 0;
  for (const ScenarioFrame& f : s.frames) {
    // Axis = Ry(yaw) Rx(pitch) z = (cos p sin y, -sin p, cos p cos y).
    const cv::Vec3d axis = AxisInLeft(f.pose);
    max_yaw = std::max(max_yaw, std::abs(std::atan2(axis[0], axis[2])) * 180 / CV_PI);
    max_pitch = std::max(max_pitch, std::abs(std::asin(axis[1])) * 180 / CV_PI);
  }
  EXPECT_NEAR(max_yaw, 15, 1e-6);
  EXPECT_NEAR(max_pitch, 15, 1e-6);
  Summary("attitude motion px/frame", MotionPx(s));
}

// The fraction of `num` points on the circle of `radius_mm` about the coupling axis at
// axial depth `depth_mm` (drogue frame) whose left-camera line of sight the probe blocks.
double ProbeCover(const Scenario& s, int i, double radius_mm, double depth_mm) {
  const ScenarioFrame& f = s.frames[i];
  int covered = 0, num = 0;
  for (double r : {0.0, radius_mm / 4, radius_mm / 2, 3 * radius_mm / 4, radius_mm}) {
    for (int k = 0; k < (r == 0 ? 1 : 24); ++k, ++num) {
      const double a = 2 * CV_PI * k / 24;
      const cv::Vec3d p = f.pose.rotation_left_from_drogue *
                              cv::Vec3d(r * std::cos(a), r * std::sin(a), depth_mm) +
                          f.pose.rim_center_in_left_mm;
      const ProbeHit hit = IntersectProbe(f.probe, {0, 0, 0}, cv::normalize(p));
      covered += hit.hit && hit.distance_mm < cv::norm(p);
    }
  }
  return static_cast<double>(covered) / num;
}

TEST(MakeNamedScenario, OcclusionProbeAdvancesFromOutOfViewUntilItCoversTheHole) {
  const Scenario s = MakeNamedScenario("occlusion");
  const int n = static_cast<int>(s.frames.size());
  std::string hole_cover, outline_cover;
  for (int i = 0; i < n; ++i) {
    const ScenarioFrame& f = s.frames[i];
    ASSERT_TRUE(f.probe.enabled);
    EXPECT_NO_THROW(f.probe.Check());
    EXPECT_TRUE(HasGroundTruth(s, i));
    const double hole = ProbeCover(s, i, s.model.hole_diameter_mm / 2, s.model.depth_mm);
    const double outline = ProbeCover(s, i, s.model.OuterRadiusMm(), 0);
    hole_cover += std::to_string(std::min(9, static_cast<int>(std::lround(10 * hole))));
    outline_cover += std::to_string(std::min(9, static_cast<int>(std::lround(10 * outline))));
  }
  std::printf("occlusion: hole covered (tenths) per frame:    %s\n", hole_cover.c_str());
  std::printf("occlusion: outline covered (tenths) per frame: %s\n", outline_cover.c_str());
  // The base is out of view in both images.
  const cv::Point3d base(s.frames[0].probe.base_in_left_mm);
  const cv::Rect2d image(0, 0, s.rig.image_size.width - 1, s.rig.image_size.height - 1);
  EXPECT_FALSE(image.contains(ProjectToLeft(s.rig, {base})[0]));
  EXPECT_FALSE(image.contains(ProjectToRight(s.rig, {base})[0]));
  // The tip goes from ~1000 mm short of the coupling center to touching it.
  auto gap = [&](int i) {
    return cv::norm(cv::Vec3d(CouplingCenterInLeftMm(s.model, s.frames[i].pose)) -
                    s.frames[i].probe.tip_in_left_mm);
  };
  EXPECT_NEAR(gap(0), 1000, 1e-6);
  EXPECT_NEAR(gap(n - 1), 3, 1e-6);
  // Clear of the hole first, over all of it at the end; seen from the lower right.
  EXPECT_EQ(ProbeCover(s, 0, s.model.OuterRadiusMm(), 0), 0);
  EXPECT_EQ(ProbeCover(s, n - 1, s.model.hole_diameter_mm / 2, s.model.depth_mm), 1);
  const ScenarioFrame& last = s.frames[n - 1];
  const cv::Vec3d along = cv::normalize(last.probe.tip_in_left_mm - last.probe.base_in_left_mm);
  const cv::Point2d behind_tip =
      ProjectToLeft(s.rig, {cv::Point3d(last.probe.tip_in_left_mm - 300 * along)})[0];
  EXPECT_GT(behind_tip.x, CenterPx(s, n - 1).x);
  EXPECT_GT(behind_tip.y, CenterPx(s, n - 1).y);
  const std::array<double, 3> motion = Summary("occlusion drogue motion px/frame", MotionPx(s));
  EXPECT_LE(motion[2], 10);
}

TEST(MakeNamedScenario, PaperScenarioFollowsTheRobotArmProtocol) {
  const Scenario s = MakeNamedScenario("paper");
  const cv::Vec3d axis = s.rig.RightCenterInLeftMm() / 2;
  for (const ScenarioFrame& f : s.frames) {
    const cv::Vec3d p = f.pose.rim_center_in_left_mm;
    EXPECT_GE(p[2], 1850);
    EXPECT_LE(p[2], 2150);
    EXPECT_LE(std::abs(p[0] - axis[0]), 400 + 1e-9);
    EXPECT_LE(std::abs(p[1] - axis[1]), 400 + 1e-9);
    EXPECT_NEAR(cv::norm(f.pose.rotation_left_from_drogue - cv::Matx33d::eye()), 0, 1e-12);
  }
}

TEST(MakeNamedScenario, UnknownNameThrowsListingTheKnownNames) {
  try {
    MakeNamedScenario("no-such-scenario");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("paper-horizontal"), std::string::npos) << e.what();
  }
}

// FNV-1a of an image's bytes.
std::uint64_t Fnv1a(const cv::Mat& image) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (int v = 0; v < image.rows; ++v) {
    const unsigned char* row = image.ptr<unsigned char>(v);
    for (std::size_t i = 0; i < image.cols * image.elemSize(); ++i) h = (h ^ row[i]) * 0x100000001b3ULL;
  }
  return h;
}

// The hashes were taken from the renderer before the appearance options (materials, sun,
// sky, bore, motion blur, defocus, vignetting, JPEG) existed: with all of them at their
// defaults (off) the images must not change by one byte.
TEST(RenderScenarioFrame, DefaultAppearanceGivesTheImagesOfTheRendererBeforeTheOptions) {
  Scenario s = MakeNamedScenario("smoke", 1, SmallPaperRig({320, 240}));
  const std::uint64_t expected[2][2] = {{0xf233524e18176d45ULL, 0xdc189a2c9ba64476ULL},
                                        {0xf09dd69c865ad70dULL, 0x8a7e115d8f96ae11ULL}};
  for (int i = 0; i < 2; ++i) {
    s.frames[i].background.image = "";  // the seeded procedural texture: no file dependence
    const StereoFrame frame = RenderScenarioFrame(s, i);
    EXPECT_EQ(Fnv1a(frame.left), expected[i][0]) << i;
    EXPECT_EQ(Fnv1a(frame.right), expected[i][1]) << i;
  }
}

TEST(RenderScenarioFrame, SameSeedGivesIdenticalBytesAndOtherSeedsChangeTheNoise) {
  const Scenario a = MakeNamedScenario("smoke", 5, SmallPaperRig({320, 240}));
  const StereoFrame first = RenderScenarioFrame(a, 1);
  const StereoFrame again = RenderScenarioFrame(a, 1);
  EXPECT_EQ(cv::norm(first.left, again.left, cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(first.right, again.right, cv::NORM_INF), 0);
  Scenario b = a;
  b.seed = 6;
  const StereoFrame other = RenderScenarioFrame(b, 1);
  EXPECT_EQ(cv::norm(first.left_radiance, other.left_radiance, cv::NORM_INF), 0);
  EXPECT_GT(cv::norm(first.left, other.left, cv::NORM_L1), 0);
  ASSERT_TRUE(first.ground_truth.has_value());
  EXPECT_EQ(first.ground_truth->frame, 1);
}

TEST(RenderScenarioFrame, GroundTruthSurvivesTheDatasetFiles) {
  const Scenario s = MakeNamedScenario("smoke", 1, SmallPaperRig({320, 240}));
  const fs::path dir = TempDir("dataset");
  {
    DatasetWriter writer(dir.string(), s.rig);
    for (int i = 0; i < static_cast<int>(s.frames.size()); ++i) {
      const StereoFrame frame = RenderScenarioFrame(s, i);
      writer.Add(i, frame.left, frame.right, frame.ground_truth);
    }
    writer.Finish();
  }
  // Independent route: the files alone, through cv::projectPoints.
  const StereoRig rig = ReadStereoRig((dir / "calib.yaml").string());
  const std::vector<GroundTruthRow> rows = ReadGroundTruth((dir / "groundtruth.csv").string());
  ASSERT_EQ(rows.size(), s.frames.size());
  for (const GroundTruthRow& row : rows) {
    std::vector<cv::Point2d> projected;
    cv::projectPoints(std::vector<cv::Point3d>{row.center_in_left_mm}, cv::Vec3d(0, 0, 0),
                      cv::Vec3d(0, 0, 0), rig.K1, rig.D1, projected);
    EXPECT_NEAR(row.center_px.x, projected[0].x, 1e-3);
    EXPECT_NEAR(row.center_px.y, projected[0].y, 1e-3);
    EXPECT_NEAR(cv::norm(row.axis_in_left), 1, 1e-6);
  }
  const Dataset dataset = Dataset::Open(dir.string());
  EXPECT_EQ(dataset.num_frames(), 2);
  EXPECT_TRUE(dataset.Load(1).error.empty());
}


// A drogue with a wide plain rim annulus in front of a flat dark sky, `exposure_ms` long,
// moving along +x at `speed_mm_per_s`.
Scenario MovingEdgeScenario(double exposure_ms, double speed_mm_per_s) {
  Scenario s;
  s.rig = SmallPaperRig({640, 480});
  s.model.texture_contrast = 0;
  s.model.num_struts = 0;
  s.model.rim_annulus_width_mm = 60;
  ScenarioFrame f;
  f.pose = FacingPose({0, 0, 2000});
  f.background.type = "sky";
  f.background.horizon_gray = f.background.zenith_gray = 30;
  f.sensor.exposure_ms = exposure_ms;
  f.velocity_mm_per_s = {speed_mm_per_s, 0, 0};
  s.frames = {f};
  return s;
}

// The width of the ramp from `low` to `high` on row `v` of `image` between columns u0 and
// u1: 6 * sum p (1 - p) for p the normalized profile (exactly the length of a linear ramp).
double RampWidthPx(const cv::Mat& image, int v, int u0, int u1, double low, double high) {
  double sum = 0;
  for (int u = u0; u <= u1; ++u) {
    const double p = std::clamp((image.at<float>(v, u) - low) / (high - low), 0.0, 1.0);
    sum += p * (1 - p);
  }
  return 6 * sum;
}

TEST(RenderScenarioFrame, MotionBlurOfAMovingEdgeIsVelocityTimesExposureWideAndTheTruthIsMidExposure) {
  const Scenario still = MovingEdgeScenario(0, 0);
  const Scenario moving = MovingEdgeScenario(10, 2000);  // 20 mm during the exposure
  const StereoFrame a = RenderScenarioFrame(still, 0);
  const StereoFrame b = RenderScenarioFrame(moving, 0);
  ASSERT_TRUE(a.ground_truth && b.ground_truth);
  EXPECT_EQ(a.ground_truth->center_px, b.ground_truth->center_px);
  EXPECT_EQ(cv::Vec3d(a.ground_truth->center_in_left_mm), cv::Vec3d(b.ground_truth->center_in_left_mm));
  const double f = still.rig.K1(0, 0);
  const double expected_px = f * 20 / 2000;  // the rim plane's motion in the image
  const int v = cvRound(a.ground_truth->center_px.y);
  const double edge_u = a.ground_truth->center_px.x - f * still.model.OuterRadiusMm() / 2000;
  const int u0 = static_cast<int>(edge_u - expected_px - 4), u1 = static_cast<int>(edge_u + expected_px + 4);
  const double low = 30, high = a.left_radiance.at<float>(v, u1 + 3);
  const double sharp = RampWidthPx(a.left_radiance, v, u0, u1, low, high);
  const double blurred = RampWidthPx(b.left_radiance, v, u0, u1, low, high);
  std::printf("edge ramp: still %.2f px, moving %.2f px (expected %.2f)\n", sharp, blurred, expected_px);
  EXPECT_LT(sharp, 1.6);  // one anti-aliased pixel: at most 6 * 0.25
  EXPECT_NEAR(blurred, expected_px, 0.08 * expected_px + 0.5);
}

TEST(MakeNamedScenario, AppearanceScenariosAreSeededAndKeepTheirTruthExact) {
  const StereoRig rig = SmallPaperRig({320, 240});
  for (const std::string name : {"glare", "backlit", "motion-blur", "exposure", "compressed", "realistic"}) {
    const Scenario a = MakeNamedScenario(name, 4, rig);
    const Scenario b = MakeNamedScenario(name, 4, rig);
    const int i = name == "realistic" ? 7 : 3;
    const StereoFrame fa = RenderScenarioFrame(a, i);
    EXPECT_EQ(cv::norm(fa.left, RenderScenarioFrame(b, i).left, cv::NORM_INF), 0) << name;
    ASSERT_TRUE(fa.ground_truth) << name;
    const cv::Point3d center = CouplingCenterInLeftMm(a.model, a.frames[i].pose);
    EXPECT_EQ(fa.ground_truth->center_px, ProjectToLeft(rig, {center})[0]) << name;
  }
  // The realistic mix draws every effect somewhere in its 60 frames.
  const Scenario r = MakeNamedScenario("realistic", 1);
  int sky = 0, ahead = 0, blur = 0, defocus = 0, jpeg = 0, tanker = 0;
  for (const ScenarioFrame& f : r.frames) {
    sky += f.background.type == "sky";
    tanker += f.background.tanker_height_mm > 0;
    ahead += f.lighting.direction_to_light_in_left[2] > 0;
    blur += f.sensor.exposure_ms > 0;
    defocus += f.sensor.focus_distance_mm > 0;
    jpeg += f.sensor.jpeg_quality > 0;
  }
  for (const int count : {sky, ahead, blur, defocus, jpeg, tanker}) EXPECT_GT(count, 3);
  EXPECT_GE(r.model.num_struts, 8);
  EXPECT_LE(r.model.num_struts, 16);
  EXPECT_NE(r.model.panel_pattern_seed, 0u);
}

TEST(MakeNamedScenario, ExposureScenarioGainsDifferByAtMost2x) {
  double largest = 1;
  for (const ScenarioFrame& f : MakeNamedScenario("exposure", 2).frames) {
    const double ratio = std::max(f.sensor.gain_right / f.sensor.gain_left,
                                  f.sensor.gain_left / f.sensor.gain_right);
    EXPECT_LE(ratio, 2 + 1e-12);
    largest = std::max(largest, ratio);
  }
  EXPECT_GT(largest, 1.6);
}

// Sweep scenarios: the level sets exactly its factor, the poses are those of every level.
TEST(MakeSweepScenario, EachLevelSetsOnlyItsFactorOnTheSamePoses) {
  const Scenario reference = MakeSweepScenario("noise", 1.5, 3);
  ASSERT_EQ(reference.frames.size(), static_cast<std::size_t>(kSweepFramesPerLevel));
  const double fx = reference.rig.K1(0, 0);
  const ScenarioFrame defaults;
  const Scenario matte = MakeSweepScenario("glare", 0, 3);
  for (const SweepFactor& factor : SweepFactors()) {
    ASSERT_EQ(factor.levels.size(), 5u) << factor.name;
    for (double level : factor.levels) {
      const Scenario s = MakeSweepScenario(factor.name, level, 3);
      ASSERT_EQ(s.frames.size(), reference.frames.size());
      const bool glare = factor.name == "glare";
      EXPECT_EQ(s.model.coupling_specular, glare ? level : 0) << factor.name;
      EXPECT_EQ(s.model.canopy_specular, glare ? 0.2 * level : 0) << factor.name;
      EXPECT_EQ(s.model.bore_depth_mm, 0);
      for (std::size_t i = 0; i < s.frames.size(); ++i) {
        const ScenarioFrame& f = s.frames[i];
        EXPECT_EQ(f.pose.rim_center_in_left_mm, reference.frames[i].pose.rim_center_in_left_mm);
        EXPECT_EQ(f.pose.rotation_left_from_drogue, reference.frames[i].pose.rotation_left_from_drogue);
        EXPECT_EQ(f.sensor.read_noise_gray, factor.name == "noise" ? level : defaults.sensor.read_noise_gray);
        EXPECT_EQ(f.sensor.jpeg_quality, factor.name == "jpeg" ? level : 0);
        EXPECT_EQ(f.background.type, glare ? "sky" : "photo");
        EXPECT_EQ(f.lighting.sun_angular_diameter_deg > 0, glare);
        const cv::Point3d center = CouplingCenterInLeftMm(s.model, f.pose);
        if (factor.name == "motion-blur" && level > 0) {
          // The coupling center's travel over the exposure, projected: the level (perspective
          // and distortion bend it by well under kTravelTolerance).
          constexpr double kTravelTolerance = 0.03;
          const double half_s = f.sensor.exposure_ms / 2000;
          const std::vector<cv::Point2d> ends = ProjectToLeft(
              s.rig, {CouplingCenterInLeftMm(s.model, PoseAtTime(f, -half_s)),
                      CouplingCenterInLeftMm(s.model, PoseAtTime(f, half_s))});
          EXPECT_NEAR(cv::norm(ends[1] - ends[0]), level, kTravelTolerance * level);
        } else {
          EXPECT_EQ(f.sensor.exposure_ms, 0) << factor.name;
        }
        if (factor.name == "defocus" && level > 0) {
          // The sensor's disc diameter (sensor.h) at the coupling center's depth.
          const double disc_px = fx * f.sensor.aperture_mm *
                                 std::abs(1 / center.z - 1 / f.sensor.focus_distance_mm);
          EXPECT_NEAR(disc_px, level, 1e-9);
        } else {
          EXPECT_EQ(f.sensor.focus_distance_mm, 0) << factor.name;
        }
        if (glare) {
          EXPECT_EQ(f.lighting.direction_to_light_in_left,
                    matte.frames[i].lighting.direction_to_light_in_left);
        }
      }
    }
  }
}

TEST(MakeSweepScenario, RejectsAnUnknownFactorAndLevelsOutOfRange) {
  EXPECT_THROW(MakeSweepScenario("no-such-factor", 1), InputError);
  EXPECT_THROW(MakeSweepScenario("noise", -1), InputError);
  EXPECT_THROW(MakeSweepScenario("glare", 1.5), InputError);
  EXPECT_THROW(MakeSweepScenario("jpeg", 0), InputError);
  EXPECT_THROW(MakeSweepScenario("jpeg", 40.5), InputError);
  EXPECT_THROW(MakeSweepScenario("motion-blur", std::nan("")), InputError);
}

}  // namespace
}  // namespace drogue
