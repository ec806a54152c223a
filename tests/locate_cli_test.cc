// End-to-end: `drogue render` a smoke dataset, then `drogue locate` (with stage 1, no box)
// and `drogue track` on it find the ground-truth center, and the same one on the same
// frame; bad input exits with 2.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "drogue/dataset/dataset.h"
#include "run_drogue.h"

namespace {

namespace fs = std::filesystem;

// Above stereo-model's bound on a noisy render at 2 m (kNoisyTolerancePx of
// center/stereo_model_test.cc): the smoke frames are such renders, boxed by stage 1.
constexpr double kCenterTolerancePx = 0.2;
// locate and track run the same stage 1 and stages 2-3 on the first frame of a track: the
// same computation on the same pixels, and JSON numbers read back exactly.
constexpr double kSameCenterTolerancePx = 1e-9;

class LocateCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("drogue_locate_cli_test_" + std::to_string(getpid()));
    const CommandRun render = RunDrogue("render --scenario smoke --out " + dir_.string());
    ASSERT_EQ(render.exit_code, 0) << render.err;
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static std::string Frame(const std::string& side) {
    return drogue::FramePath(dir_.string(), side, 0);
  }
  static fs::path dir_;
};
fs::path LocateCli::dir_;

TEST_F(LocateCli, FindsTheGroundTruthCenterWithoutABox) {
  const CommandRun run = RunDrogue("locate --calib " + (dir_ / "calib.yaml").string() +
                                   " --left " + Frame("left") + " --right " + Frame("right"));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json j = nlohmann::json::parse(run.out);
  ASSERT_EQ(j["status"], "ok") << run.out;
  const auto truth = *drogue::Dataset::Open(dir_.string()).GroundTruthFor(0);
  EXPECT_NEAR(j["center_px"][0].get<double>(), truth.center_px.x, kCenterTolerancePx);
  EXPECT_NEAR(j["center_px"][1].get<double>(), truth.center_px.y, kCenterTolerancePx);
  EXPECT_NEAR(j["center_mm"][2].get<double>(), truth.center_in_left_mm.z, 2.0);
}

TEST_F(LocateCli, TracksEveryFrameOfTheDataset) {
  const CommandRun run = RunDrogue("track " + dir_.string());
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const drogue::Dataset dataset = drogue::Dataset::Open(dir_.string());
  std::stringstream lines(run.out);
  std::string line;
  int count = 0;
  while (std::getline(lines, line)) {
    const nlohmann::json j = nlohmann::json::parse(line);
    const auto truth = *dataset.GroundTruthFor(j["frame"].get<int>());
    ASSERT_EQ(j["status"], "ok") << line;
    EXPECT_EQ(j["frame"], dataset.frame_ids()[count]) << line;  // read ahead, in order
    EXPECT_NEAR(j["center_px"][0].get<double>(), truth.center_px.x, kCenterTolerancePx);
    EXPECT_NEAR(j["center_px"][1].get<double>(), truth.center_px.y, kCenterTolerancePx);
    EXPECT_GE(j["latency_ms"].get<double>(), 0) << line;
    ++count;
  }
  EXPECT_EQ(count, dataset.num_frames());
  EXPECT_NE(run.err.find(" frames/s"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("latency  median"), std::string::npos) << run.err;
}

TEST_F(LocateCli, LocateWithoutABoxAndTrackGiveTheSameCenter) {
  const CommandRun located = RunDrogue("locate --calib " + (dir_ / "calib.yaml").string() +
                                       " --left " + Frame("left") + " --right " + Frame("right"));
  ASSERT_EQ(located.exit_code, 0) << located.err;
  const nlohmann::json l = nlohmann::json::parse(located.out);
  ASSERT_EQ(l["status"], "ok") << located.out;
  const CommandRun tracked = RunDrogue("track " + dir_.string());
  ASSERT_EQ(tracked.exit_code, 0) << tracked.err;
  const nlohmann::json t = nlohmann::json::parse(tracked.out.substr(0, tracked.out.find('\n')));
  ASSERT_EQ(t["frame"], 0);
  ASSERT_EQ(t["status"], "ok") << tracked.out;
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(l["center_px"][i].get<double>(), t["center_px"][i].get<double>(),
                kSameCenterTolerancePx);
  }
  EXPECT_EQ(l["box"], t["box"]);
}

TEST_F(LocateCli, RejectsABadBoxAndAMissingImageWithExitTwo) {
  const std::string calib = (dir_ / "calib.yaml").string();
  const CommandRun small = RunDrogue("locate --calib " + calib + " --left " + Frame("left") +
                                     " --right " + Frame("right") + " --box 1,1,5,5");
  EXPECT_EQ(small.exit_code, 2);
  EXPECT_NE(small.err.find("too small"), std::string::npos) << small.err;
  const CommandRun missing = RunDrogue("locate --calib " + calib + " --left /nonexistent.png --right " +
                                       Frame("right"));
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("/nonexistent.png"), std::string::npos) << missing.err;
  EXPECT_TRUE(missing.out.empty());
}

TEST_F(LocateCli, TrackSkipsUnreadableAndUnpairedFramesAndGoesOn) {
  // A copy of the dataset with frame 2 on the left only and an empty right frame 3.
  const fs::path copy = dir_.string() + "_bad";
  fs::remove_all(copy);
  fs::copy(dir_, copy, fs::copy_options::recursive);
  fs::copy(Frame("left"), drogue::FramePath(copy.string(), "left", 2));
  fs::copy(Frame("left"), drogue::FramePath(copy.string(), "left", 3));
  std::ofstream(drogue::FramePath(copy.string(), "right", 3)).close();
  const CommandRun run = RunDrogue("track " + copy.string());
  fs::remove_all(copy);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.err.find("left/ has 4 frames, right/ 3"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("skipped: " + drogue::FramePath(copy.string(), "right", 2) + ": missing"),
            std::string::npos) << run.err;
  std::stringstream lines(run.out);
  std::string line;
  std::vector<std::string> status;
  while (std::getline(lines, line)) status.push_back(nlohmann::json::parse(line)["status"]);
  EXPECT_EQ(status, (std::vector<std::string>{"ok", "ok", "lost", "lost"})) << run.out;
  const CommandRun video = RunDrogue("track --calib " + (dir_ / "calib.yaml").string() +
                                     " --left-video /nonexistent.avi --right-video /nonexistent.avi");
  EXPECT_EQ(video.exit_code, 2);
  EXPECT_NE(video.err.find("/nonexistent.avi: no such video file"), std::string::npos) << video.err;
}

}  // namespace
