#include "drogue/sim/scenario_file.h"

#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "drogue/camera/calibration_io.h"
#include "drogue/util/error.h"

namespace drogue {
namespace {

namespace fs = std::filesystem;

fs::path TempDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("drogue_scenario_file_test_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

fs::path WriteFile(const fs::path& path, const std::string& text) {
  std::ofstream(path) << text;
  return path;
}

TEST(LoadScenarioFile, ReadsASweepWithOverridesAndARelativeCalibration) {
  const fs::path dir = TempDir("sweep");
  WriteStereoRig(SmallPaperRig({320, 240}), (dir / "rig.yaml").string());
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
  EXPECT_EQ(s.rig.image_size, SmallPaperRig({320, 240}).image_size);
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

TEST(LoadScenarioFile, ReadsTheAppearanceKeysAndRefusesTheirBadValuesNamingTheKey) {
  const fs::path dir = TempDir("appearance");
  const std::string head = R"(%YAML:1.0
---
model: { panel_pattern_seed: 5, num_struts: 12, coupling_specular: 0.8, coupling_roughness: 0.04,
         coupling_bevel_deg: 30, canopy_specular: 0.1, canopy_roughness: 0.2,
         bore_depth_mm: 40, bore_albedo: 0.45 }
lighting: { sun_angular_diameter_deg: 0.53, sun_gray: 4000, sun_halo_gray: 60, sun_halo_deg: 4 }
background: { type: sky, horizon_gray: 230, zenith_gray: 150, cloud_cover: 0.4, cloud_gray: 240,
              cloud_cell_deg: 3, tanker_height_mm: 3000, tanker_near_mm: 9000,
              tanker_far_mm: 30000, tanker_half_width_mm: 2000, tanker_albedo: 0.4 }
)";
  const fs::path file = WriteFile(dir / "appearance.yaml", head + R"(sensor: { exposure_ms: 6, exposure_subframes: 5, focus_distance_mm: 2500, aperture_mm: 4,
          vignetting: 0.3, jpeg_quality: 40 }
poses:
  - { position_mm: [-117, 0, 2000], velocity_mm_s: [800, -100, 0], angular_velocity_deg_s: [0, 0, 30] }
)");
  const Scenario s = LoadScenarioFile(file.string());
  EXPECT_EQ(s.model.panel_pattern_seed, 5u);
  EXPECT_DOUBLE_EQ(s.model.coupling_specular, 0.8);
  EXPECT_DOUBLE_EQ(s.model.coupling_roughness, 0.04);
  EXPECT_DOUBLE_EQ(s.model.coupling_bevel_deg, 30);
  EXPECT_DOUBLE_EQ(s.model.canopy_specular, 0.1);
  EXPECT_DOUBLE_EQ(s.model.canopy_roughness, 0.2);
  EXPECT_DOUBLE_EQ(s.model.bore_depth_mm, 40);
  EXPECT_DOUBLE_EQ(s.model.bore_albedo, 0.45);
  ASSERT_EQ(s.frames.size(), 1u);
  const ScenarioFrame& f = s.frames[0];
  EXPECT_DOUBLE_EQ(f.lighting.sun_angular_diameter_deg, 0.53);
  EXPECT_DOUBLE_EQ(f.lighting.sun_gray, 4000);
  EXPECT_DOUBLE_EQ(f.lighting.sun_halo_gray, 60);
  EXPECT_DOUBLE_EQ(f.lighting.sun_halo_deg, 4);
  EXPECT_EQ(f.background.type, "sky");
  EXPECT_DOUBLE_EQ(f.background.horizon_gray, 230);
  EXPECT_DOUBLE_EQ(f.background.zenith_gray, 150);
  EXPECT_DOUBLE_EQ(f.background.cloud_cover, 0.4);
  EXPECT_DOUBLE_EQ(f.background.cloud_gray, 240);
  EXPECT_DOUBLE_EQ(f.background.cloud_cell_deg, 3);
  EXPECT_DOUBLE_EQ(f.background.tanker_height_mm, 3000);
  EXPECT_DOUBLE_EQ(f.background.tanker_near_mm, 9000);
  EXPECT_DOUBLE_EQ(f.background.tanker_far_mm, 30000);
  EXPECT_DOUBLE_EQ(f.background.tanker_half_width_mm, 2000);
  EXPECT_DOUBLE_EQ(f.background.tanker_albedo, 0.4);
  EXPECT_DOUBLE_EQ(f.sensor.exposure_ms, 6);
  EXPECT_EQ(f.sensor.exposure_subframes, 5);
  EXPECT_DOUBLE_EQ(f.sensor.focus_distance_mm, 2500);
  EXPECT_DOUBLE_EQ(f.sensor.aperture_mm, 4);
  EXPECT_DOUBLE_EQ(f.sensor.vignetting, 0.3);
  EXPECT_EQ(f.sensor.jpeg_quality, 40);
  EXPECT_EQ(f.velocity_mm_per_s, cv::Vec3d(800, -100, 0));
  EXPECT_EQ(f.angular_velocity_deg_per_s, cv::Vec3d(0, 0, 30));

  for (const auto& [text, key] : std::vector<std::pair<std::string, std::string>>{
           {"sensor: { jpeg_quality: 101 }", "sensor.jpeg_quality"},
           {"sensor: { jpeg_quality: 40.5 }", "sensor.jpeg_quality"},
           {"sensor: { exposure_subframes: 17 }", "sensor.exposure_subframes"},
           {"sensor: { exposure_subframes: 4 }", "exposure_subframes"},
           {"sensor: { vignetting: 1 }", "vignetting"},
           {"sensor: { exposure_ms: -2 }", "exposure_ms"},
           {"model: { bore_depth_mm: 2000 }", "bore_depth_mm"},
           {"model: { coupling_specular: \"shiny\" }", "model.coupling_specular"},
           {"lighting: { sun_angular_diameter_deg: 45 }", "sun_angular_diameter_deg"},
           {"background: { type: clouds }", "type"},
           {"background: { type: 3 }", "background.type"},
           {"background: { cloud_cover: 2 }", "cloud_cover"}}) {
    const fs::path bad = WriteFile(dir / "bad.yaml", "%YAML:1.0\n---\n" + text +
                                                     "\nposes:\n  - { position_mm: [-117, 0, 2000] }\n");
    try {
      LoadScenarioFile(bad.string());
      ADD_FAILURE() << text << ": expected InputError";
    } catch (const InputError& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find(bad.string()), std::string::npos) << message;
      EXPECT_NE(message.find(key), std::string::npos) << text << ": " << message;
    }
  }
  const fs::path bad_velocity = WriteFile(dir / "velocity.yaml", "%YAML:1.0\n---\nposes:\n"
      "  - { position_mm: [-117, 0, 2000], velocity_mm_s: [1, 2] }\n");
  EXPECT_THROW(LoadScenarioFile(bad_velocity.string()), InputError);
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

TEST(LoadScenarioFile, ReadsTheProbeForEveryFrameAndRequiresItsEnds) {
  const fs::path dir = TempDir("probe");
  const fs::path file = WriteFile(dir / "probe.yaml", R"(%YAML:1.0
---
probe: { base_mm: [350, 450, 300], tip_mm: [117, 0, 1900], radius_mm: 20 }
sweep: { start_mm: [0, 0, 2000], end_mm: [100, 0, 2000], steps: 3 }
)");
  const Scenario s = LoadScenarioFile(file.string());
  ASSERT_EQ(s.frames.size(), 3u);
  for (const ScenarioFrame& f : s.frames) {
    EXPECT_TRUE(f.probe.enabled);
    EXPECT_EQ(f.probe.base_in_left_mm, cv::Vec3d(350, 450, 300));
    EXPECT_EQ(f.probe.tip_in_left_mm, cv::Vec3d(117, 0, 1900));
    EXPECT_DOUBLE_EQ(f.probe.radius_mm, 20);
    EXPECT_DOUBLE_EQ(f.probe.albedo, ProbeOptions{}.albedo);
  }
  EXPECT_FALSE(LoadScenarioFile(WriteFile(dir / "none.yaml", R"(%YAML:1.0
---
poses: [ { position_mm: [0, 0, 2000] } ]
)").string()).frames[0].probe.enabled);
  const fs::path bad = WriteFile(dir / "bad.yaml", R"(%YAML:1.0
---
probe: { base_mm: [350, 450, 300] }
poses: [ { position_mm: [0, 0, 2000] } ]
)");
  try {
    LoadScenarioFile(bad.string());
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("probe.tip_mm"), std::string::npos) << e.what();
  }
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

// The InputError's message of LoadScenarioFile on `text` ("" if nothing was thrown).
std::string LoadError(const fs::path& path, const std::string& text) {
  try {
    LoadScenarioFile(WriteFile(path, text).string());
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// Seen fuzzing (fuzz/fuzz_scenario): a section or a pose that is not a map was refused with
// OpenCV's assertion text ("isMap()") instead of a message naming the key.
TEST(LoadScenarioFile, ASectionThatIsNotAMapIsAnInputErrorNamingIt) {
  const fs::path dir = TempDir("not_a_map");
  const std::string head = "%YAML:1.0\n---\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"model: 3\nsweep: { start_mm: [0, 0, 2000], end_mm: [0, 0, 2000], steps: 1 }\n",
       "key 'model' must be a map of keys"},
      {"sweep: [1, 2]\n", "key 'sweep' must be a map of keys"},
      {"poses:\n  - 5\n", "key 'poses[0]' must be a map of keys"},
      {"probe: on\nposes:\n  - { position_mm: [0, 0, 2000] }\n", "key 'probe' must be a map"},
  };
  for (const auto& [body, expected] : cases) {
    const fs::path path = dir / "scenario.yaml";
    const std::string message = LoadError(path, head + body);
    EXPECT_NE(message.find(path.string() + ": " + expected), std::string::npos) << message;
  }
}

TEST(LoadScenarioFile, SizesAndCountsOutOfTheirRangesAreRefusedNamingTheFileAndTheKey) {
  const fs::path dir = TempDir("limits");
  const std::string head = "%YAML:1.0\n---\n";
  const std::string pose = "poses:\n  - { position_mm: [0, 0, 2000] }\n";
  struct Case {
    std::string name, text, expected;
  };
  std::string many_poses = head + "poses:\n";
  for (int i = 0; i <= 100000; ++i) many_poses += "  - { position_mm: [0, 0, 2000] }\n";
  const std::vector<Case> cases = {
      {"steps", head + "sweep: { start_mm: [0, 0, 2000], end_mm: [1, 0, 2000], steps: 1000000000 }\n",
       "key 'sweep.steps' must be in [1, 100000]"},
      {"steps_fraction", head + "sweep: { start_mm: [0, 0, 2000], end_mm: [1, 0, 2000], steps: 2.5 }\n",
       "key 'sweep.steps' must be an integer"},
      {"poses", many_poses, "key 'poses' has more than 100000 entries"},
      {"bands", head + "model: { num_bands: 1e9 }\n" + pose, "key 'model.num_bands' must be in [1, 1000]"},
      {"blur", head + "sensor: { blur_sigma_px: 1e6 }\n" + pose,
       "key 'sensor.blur_sigma_px' must be in [0, 100]"},
      {"huge", head + "lighting: { ambient: 1e300 }\n" + pose, "key 'lighting.ambient' must be in"},
      {"seed", head + "seed: -1\n" + pose, "key 'seed' must be in [0, 2147483647]"},
      {"hex", head + "model: { num_bands: 0x10 }\n" + pose, "line 3: key model: '0x10' is not a decimal integer"},
      {"wrap", head + "seed: 4294967297\n" + pose, "line 3: key seed: 4294967297 is outside"},
      {"no_frame", head + "poses:\n  - { position_mm: [100000, 0, 2000] }\n",
       "key 'poses' gives no frame to render"},
      {"parse", head + "poses: [ { position_mm: [1, 2 }\n", "parse.yaml(3): "},
  };
  for (const Case& c : cases) {
    const fs::path file = dir / (c.name + ".yaml");
    const std::string message = LoadError(file, c.text);
    EXPECT_EQ(message.rfind(file.string() + ": ", 0), 0u) << c.name << ": " << message;
    EXPECT_NE(message.find(c.expected), std::string::npos) << c.name << ": " << message;
  }
  EXPECT_EQ(LoadError(dir / "fine.yaml", head + "model: { num_bands: 1000 }\n" + pose), "");
}

TEST(LoadScenarioFile, TheCommittedExampleFilesLoad) {
  // One pose of the unseen renders falls partly outside the image of the distorted lens: skipped.
  const std::vector<std::pair<const char*, int>> files = {
      {"sweep-horizontal.yaml", 0}, {"poses-tilted.yaml", 0}, {"probe-fixed.yaml", 0},
      {"unseen.yaml", 1},           {"unseen-paper-like.yaml", 1}, {"fresh-a.yaml", 0},
      {"fresh-b.yaml", 0},          {"realistic-sequence.yaml", 0}, {"lit-bore-wall.yaml", 0}};
  for (const auto& [name, skipped] : files) {
    const Scenario s = LoadScenarioFile(std::string(DROGUE_DATA_DIR) + "/scenarios/" + name);
    EXPECT_FALSE(s.frames.empty()) << name;
    EXPECT_EQ(s.skipped_frames, skipped) << name;
  }
}

}  // namespace
}  // namespace drogue
