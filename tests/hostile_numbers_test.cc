// End-to-end: hostile numbers and sizes (issue 14, part B). Each case writes its bad input
// into a temporary directory, runs `drogue`, and expects exit status 2 with one stderr line
// "drogue: error: ..." naming the file or flag and the key as the user wrote it.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "drogue/camera/calibration_io.h"
#include "drogue/dataset/dataset.h"
#include "run_drogue.h"

namespace {

namespace fs = std::filesystem;

// The size of the test datasets' calibration and frames.
const cv::Size kImageSize(64, 48);

class HostileNumbers : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("drogue_hostile_numbers_test_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string Write(const std::string& name, const std::string& text) const {
    const fs::path path = dir_ / name;
    fs::create_directories(path.parent_path());
    std::ofstream(path) << text;
    return path.string();
  }
  // A dataset DIR with calib.yaml and frame 0 on the given sides (the pixels are not read
  // before the checks under test).
  std::string Dataset(const std::vector<std::string>& sides) const {
    const fs::path dataset = dir_ / "data";
    fs::create_directories(dataset);
    drogue::WriteStereoRig(drogue::SmallPaperRig(kImageSize), (dataset / "calib.yaml").string());
    for (const std::string& side : sides) {
      fs::create_directories(dataset / side);
      cv::imwrite(drogue::FramePath(dataset.string(), side, 0),
                  cv::Mat(kImageSize, CV_8UC1, cv::Scalar(128)));
    }
    return dataset.string();
  }

  fs::path dir_;
};

// Exit status 2 and exactly one stderr line, "drogue: error: " followed by text holding each
// of `named` (the file or flag, then the key and problem).
void ExpectOneErrorLine(const CommandRun& run, const std::vector<std::string>& named) {
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_EQ(run.err.rfind("drogue: error: ", 0), 0u) << run.err;
  ASSERT_FALSE(run.err.empty());
  EXPECT_EQ(run.err.find('\n'), run.err.size() - 1) << run.err;
  for (const std::string& text : named) {
    EXPECT_NE(run.err.find(text), std::string::npos) << "'" << text << "' not in: " << run.err;
  }
}

// Class: lax number parsing (.m, canonical YAML, groundtruth.csv, results JSON lines).
TEST_F(HostileNumbers, NumbersThatAreNotStrictlyDecimalOrOutOfRangeAreRefused) {
  std::ifstream fixture(std::string(DROGUE_CAMERA_TESTDATA_DIR) + "/paper_Calib_Results_stereo.m");
  const std::string paper((std::istreambuf_iterator<char>(fixture)), {});
  ASSERT_FALSE(paper.empty());
  const std::string bad_m = Write(
      "Calib_Results_stereo.m",
      std::regex_replace(paper, std::regex("cc_left = \\[ 967.5"), "cc_left = [ 1226.6xyz"));
  ExpectOneErrorLine(RunDrogue("calib convert " + bad_m + " --out " + (dir_ / "o.yaml").string()),
                     {bad_m + ": variable cc_left: '1226.6xyz' is not a number"});
  EXPECT_FALSE(fs::exists(dir_ / "o.yaml"));

  const std::string twice = Write("twice.m", paper + "\nnx = 640;\n");
  ExpectOneErrorLine(RunDrogue("calib show " + twice), {twice + ": variable nx is assigned 2 times"});

  const std::string calib = (dir_ / "calib.yaml").string();
  drogue::WriteStereoRig(drogue::PaperRig(), calib);
  std::ifstream written(calib);
  const std::string canonical((std::istreambuf_iterator<char>(written)), {});
  const std::string wide = Write(
      "wide.yaml", std::regex_replace(canonical, std::regex("image_width: 1936"),
                                      "image_width: 99999999999"));
  ExpectOneErrorLine(RunDrogue("calib show " + wide), {wide + ": line 3: key image_width: 99999999999 is outside"});
  drogue::StereoRig far_rig = drogue::PaperRig();
  far_rig.K1(0, 2) = 1e12;
  const std::string far_pp = (dir_ / "far_pp.yaml").string();
  drogue::WriteStereoRig(far_rig, far_pp);
  ExpectOneErrorLine(RunDrogue("calib show " + far_pp), {far_pp + ": calibration: K1 has its principal point"});

  const std::string header = "frame,u,v,X,Y,Z,ax,ay,az\n";
  Write("gt/groundtruth.csv", header + "4294967296,1,2,3,4,2000,0,0,1\n");
  const std::string results = Write("r.jsonl", "");
  ExpectOneErrorLine(RunDrogue("eval " + (dir_ / "gt").string() + " --results " + results),
                     {"groundtruth.csv: line 2: frame: 4294967296 is outside"});
  Write("gt/groundtruth.csv", header + "0,1,2,3,4,2000,0,0,0\n");
  ExpectOneErrorLine(RunDrogue("eval " + (dir_ / "gt").string() + " --results " + results),
                     {"groundtruth.csv: line 2: axis (ax,ay,az) must be a unit vector"});

  // A results value of 1e999 or 1e300 is a malformed line (the run goes on, exit 0), never
  // an internal error or an `inf` in the table.
  Write("gt/groundtruth.csv", header + "0,1,2,3,4,2000,0,0,1\n");
  const std::string line_end = R"(,2],"confidence":1,"method":"m","timing_ms":{}})";
  const std::string huge =
      Write("huge.jsonl", R"({"frame":0,"status":"ok","center_px":[1e999)" + line_end + "\n" +
                              R"({"frame":0,"status":"ok","center_px":[1e300)" + line_end + "\n");
  const CommandRun eval = RunDrogue("eval " + (dir_ / "gt").string() + " --results " + huge);
  EXPECT_EQ(eval.exit_code, 0) << eval.err;
  EXPECT_NE(eval.err.find(huge + ": line 1: malformed"), std::string::npos) << eval.err;
  EXPECT_NE(eval.err.find(huge + ": line 2: malformed: \"center_px\" must be at most 1e9"),
            std::string::npos)
      << eval.err;
  EXPECT_EQ(eval.out.find("inf"), std::string::npos) << eval.out;
}

// Class: sizes and counts of a scenario file.
TEST_F(HostileNumbers, ScenarioSizesAndCountsBeyondTheirLimitsAreRefusedNamingTheFileAndKey) {
  const std::string head = "%YAML:1.0\n---\n";
  const std::string sweep = Write(
      "sweep.yaml",
      head + "sweep: { start_mm: [0, 0, 2000], end_mm: [1, 0, 2000], steps: 1000000000 }\n");
  ExpectOneErrorLine(RunDrogue("render --scenario-file " + sweep + " --out " + (dir_ / "o").string()),
                     {sweep + ": key 'sweep.steps' must be in [1, 100000]"});
  const std::string blur = Write(
      "blur.yaml", head + "sensor: { blur_sigma_px: 1e6 }\n" +
                       "poses:\n  - { position_mm: [0, 0, 2000] }\n");
  ExpectOneErrorLine(RunDrogue("render --scenario-file " + blur + " --out " + (dir_ / "o").string()),
                     {blur + ": key 'sensor.blur_sigma_px' must be in [0, 100]"});
  const std::string outside =
      Write("outside.yaml", head + "poses:\n  - { position_mm: [100000, 0, 2000] }\n");
  ExpectOneErrorLine(
      RunDrogue("render --scenario-file " + outside + " --out " + (dir_ / "o").string()),
      {outside + ": key 'poses' gives no frame to render"});
  EXPECT_FALSE(fs::exists(dir_ / "o"));
}

// Class: numeric and empty flags.
TEST_F(HostileNumbers, FlagsOutOfRangeOrEmptyAreRefusedNamingTheFlag) {
  ExpectOneErrorLine(RunDrogue("render --scenario smoke --seed -1 --out " + (dir_ / "o").string()),
                     {"--seed: expected an integer in [0, 9223372036854775807], got '-1'"});
  EXPECT_FALSE(fs::exists(dir_ / "o"));

  const std::string data = Dataset({"left", "right"});
  const std::string calib = data + "/calib.yaml";
  const std::string pair = " --calib " + calib + " --left " + drogue::FramePath(data, "left", 0) +
                           " --right " + drogue::FramePath(data, "right", 0);
  ExpectOneErrorLine(RunDrogue("locate" + pair + " --box ''"), {"--box '': expected x,y,w,h"});
  for (const std::string box : {"0x10,1,40,40", "1,1,40,40,", "1,1,40,40xyz", "1, 1,40,40"}) {
    ExpectOneErrorLine(RunDrogue("locate" + pair + " --box '" + box + "'"),
                       {"--box '" + box + "': expected x,y,w,h"});
  }
  ExpectOneErrorLine(RunDrogue("locate" + pair + " --box 1,1,40,40 --method bogus"),
                     {"--method: expected one of box, ", "stereo-model, got 'bogus'"});
  ExpectOneErrorLine(RunDrogue("track " + data + " --loop 0 --out " + (dir_ / "r.jsonl").string()),
                     {"--loop: expected an integer in [1, 1000000], got '0'"});
  ExpectOneErrorLine(RunDrogue("train-detector --positives 1e9 --out " + (dir_ / "m.yaml").string()),
                     {"--positives: expected an integer in [1, 100000], got '1e9'"});
  ExpectOneErrorLine(RunDrogue("train-detector --trees -3 --out " + (dir_ / "m.yaml").string()),
                     {"--trees: expected an integer in [1, 10000], got '-3'"});
  EXPECT_FALSE(fs::exists(dir_ / "r.jsonl"));
  EXPECT_FALSE(fs::exists(dir_ / "m.yaml"));
  const CommandRun features = RunDrogue("locate" + pair + " --box 1,1,40,40 --features 0");
  ExpectOneErrorLine(features, {"--features: expected an integer in [1, 1000000], got '0'"});
  EXPECT_EQ(features.err.find("FeatureMatchOptions"), std::string::npos) << features.err;
  ExpectOneErrorLine(RunDrogue("locate" + pair + " --box 1,1,40,40 --min-depth 3000 --max-depth 2000"),
                     {"--max-depth must exceed --min-depth"});
}

// Class: bad input that was accepted (a dataset without right/, no ground truth for
// --box-from-groundtruth).
TEST_F(HostileNumbers, DatasetsMissingWhatTheCommandNeedsAreRefusedNamingIt) {
  const std::string left_only = Dataset({"left"});
  ExpectOneErrorLine(RunDrogue("track " + left_only + " --out " + (dir_ / "r.jsonl").string()),
                     {left_only + "/right: no such folder of the dataset"});
  fs::remove_all(left_only);
  const std::string data = Dataset({"left", "right"});
  ExpectOneErrorLine(RunDrogue("track " + data + " --box-from-groundtruth --out " +
                               (dir_ / "r.jsonl").string()),
                     {data + "/groundtruth.csv: --box-from-groundtruth needs this file"});
}

}  // namespace
