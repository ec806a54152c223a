#include "drogue/sim/scenario.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>

#include "drogue/camera/calibration_io.h"
#include "drogue/dataset/dataset.h"
#include "drogue/util/error.h"

namespace drogue {
namespace {

namespace fs = std::filesystem;

StereoRig SmallRig() {
  StereoRig rig = PaperRig();
  const double scale = 320.0 / rig.image_size.width;
  rig.image_size = cv::Size(320, 240);
  for (cv::Matx33d* K : {&rig.K1, &rig.K2}) {
    (*K)(0, 0) *= scale;
    (*K)(1, 1) *= scale;
    (*K)(0, 2) = (rig.image_size.width - 1) / 2.0;
    (*K)(1, 2) = (rig.image_size.height - 1) / 2.0;
  }
  return rig;
}

fs::path TempDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("drogue_scenario_test_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

fs::path WriteFile(const fs::path& path, const std::string& text) {
  std::ofstream(path) << text;
  return path;
}

TEST(MakeNamedScenario, EveryNamedScenarioKeepsTheDrogueInsideBothImages) {
  const std::map<std::string, std::size_t> sizes = {
      {"smoke", 2},   {"paper", 100},   {"paper-horizontal", 33}, {"paper-vertical", 33},
      {"offsets", 9}, {"hard", 40},     {"sequence", 30},         {"negatives", 20}};
  ASSERT_EQ(NamedScenarioNames().size(), sizes.size());
  for (const std::string& name : NamedScenarioNames()) {
    const Scenario s = MakeNamedScenario(name, 3);
    EXPECT_EQ(s.frames.size(), sizes.at(name)) << name;
    for (const ScenarioFrame& f : s.frames) {
      if (!f.drogue_visible) continue;
      EXPECT_TRUE(ProjectDrogueBoxes(s.rig, s.model, f.pose).inside_images) << name;
    }
  }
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

TEST(RenderScenarioFrame, SameSeedGivesIdenticalBytesAndOtherSeedsChangeTheNoise) {
  const Scenario a = MakeNamedScenario("smoke", 5, SmallRig());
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
  const Scenario s = MakeNamedScenario("smoke", 1, SmallRig());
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

TEST(LoadScenarioFile, ReadsASweepWithOverridesAndARelativeCalibration) {
  const fs::path dir = TempDir("sweep");
  WriteStereoRig(SmallRig(), (dir / "rig.yaml").string());
  const fs::path file = WriteFile(dir / "sweep.yaml", R"(%YAML:1.0
---
name: my-sweep
seed: 9
calibration: rig.yaml
model: { depth_mm: 110, num_bands: 6 }
render: { supersampling: 2 }
sensor: { read_noise_gray: 3.5, enabled: 0 }
lighting: { direction_to_light: [0, 0, -1], ambient: 0.5 }
background: { image: "", distance_mm: 7000, offset_mm: [10, 20] }
sweep: { start_mm: [-100, 0, 2000], end_mm: [100, 0, 2000], steps: 5, yaw_deg: 4 }
)");
  const Scenario s = LoadScenarioFile(file.string());
  EXPECT_EQ(s.name, "my-sweep");
  EXPECT_EQ(s.seed, 9u);
  EXPECT_EQ(s.rig.image_size, SmallRig().image_size);
  EXPECT_DOUBLE_EQ(s.model.depth_mm, 110);
  EXPECT_EQ(s.model.num_bands, 6);
  EXPECT_EQ(s.render.supersampling, 2);
  ASSERT_EQ(s.frames.size(), 5u);
  EXPECT_NEAR(s.frames[1].pose.rim_center_in_left_mm[0], -50, 1e-9);
  EXPECT_NEAR(AxisInLeft(s.frames[0].pose)[0], std::sin(4 * CV_PI / 180), 1e-12);
  EXPECT_DOUBLE_EQ(s.frames[0].sensor.read_noise_gray, 3.5);
  EXPECT_FALSE(s.frames[0].sensor.enabled);
  EXPECT_DOUBLE_EQ(s.frames[0].lighting.ambient, 0.5);
  EXPECT_EQ(s.frames[0].background.image, "");
  EXPECT_DOUBLE_EQ(s.frames[0].background.offset_mm[1], 20);
}

TEST(LoadScenarioFile, ReadsPosesAndSkipsThoseOutsideTheImages) {
  const fs::path file = WriteFile(TempDir("poses") / "poses.yaml", R"(%YAML:1.0
---
poses:
  - { position_mm: [0, 0, 2000] }
  - { position_mm: [50, -40, 2500], yaw_deg: 10, roll_deg: 45 }
  - { position_mm: [3000, 0, 2000] }
  - { position_mm: [0, 0, 2000], visible: 0 }
)");
  const Scenario s = LoadScenarioFile(file.string());
  EXPECT_EQ(s.name, "poses");
  EXPECT_EQ(s.frames.size(), 3u);
  EXPECT_EQ(s.skipped_frames, 1);
  EXPECT_FALSE(s.frames[2].drogue_visible);
}

TEST(LoadScenarioFile, MissingKeyThrowsNamingTheFileAndTheKey) {
  const fs::path file = WriteFile(TempDir("bad") / "bad.yaml", R"(%YAML:1.0
---
sweep: { start_mm: [0, 0, 2000], end_mm: [100, 0, 2000] }
)");
  try {
    LoadScenarioFile(file.string());
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(file.string()), std::string::npos) << message;
    EXPECT_NE(message.find("sweep.steps"), std::string::npos) << message;
  }
}

TEST(LoadScenarioFile, UnreadableOrMalformedFilesThrowInputError) {
  const fs::path dir = TempDir("malformed");
  EXPECT_THROW(LoadScenarioFile((dir / "absent.yaml").string()), InputError);
  const fs::path garbage = WriteFile(dir / "garbage.yaml", "%YAML:1.0\n---\nposes: [ { position_mm: [1, 2 }\n");
  EXPECT_THROW(LoadScenarioFile(garbage.string()), InputError);
  const fs::path wrong = WriteFile(dir / "wrong.yaml", "%YAML:1.0\n---\nposes:\n  - { position_mm: [1, 2] }\n");
  try {
    LoadScenarioFile(wrong.string());
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("poses[0].position_mm"), std::string::npos) << e.what();
  }
}

TEST(LoadScenarioFile, TheCommittedExampleFilesLoad) {
  for (const char* name : {"sweep-horizontal.yaml", "poses-tilted.yaml"}) {
    const Scenario s = LoadScenarioFile(std::string(DROGUE_DATA_DIR) + "/scenarios/" + name);
    EXPECT_FALSE(s.frames.empty()) << name;
    EXPECT_EQ(s.skipped_frames, 0) << name;
  }
}

}  // namespace
}  // namespace drogue
