// End-to-end: the built `drogue calib convert|show` on the paper's Bouguet fixture, a bad
// file, and `drogue calibrate` on OpenCV's sample chessboard pairs (package opencv-doc).
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "run_drogue.h"

namespace {

namespace fs = std::filesystem;

const std::string kFixture = DROGUE_CAMERA_TESTDATA_DIR "/paper_Calib_Results_stereo.m";
// |T| of the paper's T = [-234.21569 0.56396 2.83945] mm.
constexpr double kPaperBaselineMm = 234.23358;
constexpr double kBaselineToleranceMm = 1e-4;

class CalibCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("drogue_calib_cli_test_" + std::to_string(getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string Path(const std::string& name) const { return (dir_ / name).string(); }

  // Runs `drogue ARGUMENTS` (run_drogue.h).
  static CommandRun Drogue(const std::string& arguments) { return RunDrogue(arguments); }

  static std::string Read(const std::string& path) {
    std::ostringstream text;
    text << std::ifstream(path).rdbuf();
    return text.str();
  }

 private:
  fs::path dir_;
};

TEST_F(CalibCli, ConvertsThePaperFixtureAndShowsItInWordsAndJson) {
  const CommandRun convert = Drogue("calib convert " + kFixture + " --out " + Path("calib.yaml"));
  ASSERT_EQ(convert.exit_code, 0) << convert.err;
  const nlohmann::json summary = nlohmann::json::parse(convert.out);
  EXPECT_EQ(summary["format"], "bouguet-matlab");
  EXPECT_NEAR(summary["baseline_mm"].get<double>(), kPaperBaselineMm, kBaselineToleranceMm);

  const CommandRun words = Drogue("calib show " + Path("calib.yaml"));
  ASSERT_EQ(words.exit_code, 0) << words.err;
  EXPECT_NE(words.out.find("canonical format"), std::string::npos) << words.out;
  EXPECT_NE(words.out.find("image size: 1936 x 1456 px"), std::string::npos) << words.out;
  EXPECT_NE(words.out.find("fx 2788.273 px, fy 2788.503 px"), std::string::npos) << words.out;
  EXPECT_NE(words.out.find("baseline: 234.234 mm"), std::string::npos) << words.out;

  const CommandRun json = Drogue("calib show --json " + Path("calib.yaml"));
  ASSERT_EQ(json.exit_code, 0) << json.err;
  const nlohmann::json rig = nlohmann::json::parse(json.out);
  EXPECT_DOUBLE_EQ(rig["right"]["fx_px"].get<double>(), 2806.12065);
  EXPECT_DOUBLE_EQ(rig["T_mm"][0].get<double>(), -234.21569);
  // The right camera sits about one baseline along +x of the left one.
  EXPECT_NEAR(rig["right_center_in_left_mm"][0].get<double>(), 234.21, 0.01);
}

TEST_F(CalibCli, BadFileExitsWithStatusTwoAndOneLineNamingFileAndVariable) {
  std::string text = Read(kFixture);
  text.replace(text.find("fc_left = "), 10, "fc_left_typo = ");
  const std::string bad = Path("bad.m");
  std::ofstream(bad) << text;
  const CommandRun run = Drogue("calib convert " + bad + " --out " + Path("calib.yaml"));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
  EXPECT_NE(run.err.find(bad + ": missing variable fc_left"), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(Path("calib.yaml")));
}

// A parallel pair 200 mm apart (R = I): ROS puts -fx' * 0.2 m in the right P(0,3), Kalibr
// -0.2 m in T_cn_cnm1; both give T = (-200, 0, 0) mm.
TEST_F(CalibCli, ConvertsRosAndKalibrFilesOfAParallelPair) {
  const auto ros = [](double tx) {
    return "image_width: 640\nimage_height: 480\ncamera_name: cam\n"
           "camera_matrix:\n  rows: 3\n  cols: 3\n  data: [500., 0., 319.5, 0., 500., 239.5, 0., 0., 1.]\n"
           "distortion_model: plumb_bob\n"
           "distortion_coefficients:\n  rows: 1\n  cols: 5\n  data: [0., 0., 0., 0., 0.]\n"
           "rectification_matrix:\n  rows: 3\n  cols: 3\n  data: [1., 0., 0., 0., 1., 0., 0., 0., 1.]\n"
           "projection_matrix:\n  rows: 3\n  cols: 4\n  data: [500., 0., 319.5, " +
           std::to_string(tx) + ",\n         0., 500., 239.5, 0.,\n         0., 0., 1., 0.]\n";
  };
  std::ofstream(Path("left.yaml")) << ros(0);
  std::ofstream(Path("right.yaml")) << ros(-500 * 0.2);
  const std::string cam = "  camera_model: pinhole\n  intrinsics: [500, 500, 319.5, 239.5]\n"
                          "  distortion_model: radtan\n  distortion_coeffs: [0, 0, 0, 0]\n"
                          "  resolution: [640, 480]\n";
  std::ofstream(Path("camchain.yaml"))
      << "cam0:\n" << cam << "cam1:\n  T_cn_cnm1:\n  - [1, 0, 0, -0.2]\n  - [0, 1, 0, 0]\n"
      << "  - [0, 0, 1, 0]\n  - [0, 0, 0, 1]\n" << cam;
  for (const std::string& in : {"left.yaml --right " + Path("right.yaml"), std::string("camchain.yaml")}) {
    const CommandRun convert = Drogue("calib convert " + Path(in) + " --out " + Path("c.yaml"));
    ASSERT_EQ(convert.exit_code, 0) << convert.err;
    const CommandRun show = Drogue("calib show --json " + Path("c.yaml"));
    ASSERT_EQ(show.exit_code, 0) << show.err;
    const nlohmann::json rig = nlohmann::json::parse(show.out);
    EXPECT_NEAR(rig["T_mm"][0].get<double>(), -200, 1e-9) << in;
    EXPECT_NEAR(rig["rotation_deg"].get<double>(), 0, 1e-9) << in;
    EXPECT_EQ(rig["image_size"], nlohmann::json({640, 480}));
  }
  const CommandRun alone = Drogue("calib convert " + Path("left.yaml") + " --out " + Path("d.yaml"));
  EXPECT_EQ(alone.exit_code, 2);
  EXPECT_EQ(std::count(alone.err.begin(), alone.err.end(), '\n'), 1) << alone.err;
  EXPECT_NE(alone.err.find("give the right camera's file too"), std::string::npos) << alone.err;
}

TEST_F(CalibCli, ImagesOfAnotherSizeThanTheCalibrationAreRefused) {
  const std::string image = std::string(DROGUE_OPENCV_SAMPLES_DIR) + "/left01.jpg";
  ASSERT_TRUE(fs::exists(image)) << image << " missing (package opencv-doc)";
  const CommandRun run = Drogue("calib show " + kFixture + " --images '" + image + "'");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("image is 640x480 but the calibration is for 1936x1456"),
            std::string::npos)
      << run.err;
}

TEST_F(CalibCli, CalibratesOpenCvsSamplePairsAndWritesAReadableFile) {
  const std::string samples = DROGUE_OPENCV_SAMPLES_DIR;
  ASSERT_TRUE(fs::exists(samples + "/left01.jpg"))
      << samples << "/left01.jpg missing (package opencv-doc)";
  const CommandRun run = Drogue("calibrate --left '" + samples + "/left[0-9]*.jpg' --right '" +
                         samples + "/right[0-9]*.jpg' --board 9x6 --square 25 --out " +
                         Path("calib.yaml"));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json result = nlohmann::json::parse(run.out);
  EXPECT_EQ(result["pairs"].size(), 13u);
  EXPECT_LT(result["rms_stereo_px"].get<double>(), 0.5);
  // One progress line per pair, then the summary.
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 14) << run.err;
  const CommandRun show = Drogue("calib show --json " + Path("calib.yaml"));
  ASSERT_EQ(show.exit_code, 0) << show.err;
  EXPECT_NEAR(nlohmann::json::parse(show.out)["baseline_mm"].get<double>(),
              result["baseline_mm"].get<double>(), 1e-6);
}

}  // namespace
