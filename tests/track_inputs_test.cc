// End-to-end: `drogue track`'s other inputs and outputs on a rendered smoke dataset: the
// annotated overlay (video and PNGs, read back), an EuRoC/ASL layout and two shell patterns
// of the same frames, videos played as if live with --realtime, bad live inputs.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "run_drogue.h"

namespace {

namespace fs = std::filesystem;

// MJPG keeps the overlay's red center dot red at its center pixel within this (0..255).
constexpr int kVideoColorTolerance = 60;
// Runs of the same frames from two layouts are the same computation: identical numbers.
constexpr double kSameTolerancePx = 1e-9;
constexpr long long kFirstTimestampNs = 1403636579763555584;
constexpr long long kFramePeriodNs = 50000000;

std::vector<nlohmann::json> Lines(const std::string& text) {
  std::vector<nlohmann::json> lines;
  std::stringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(nlohmann::json::parse(line));
  return lines;
}

class TrackInputs : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("drogue_track_inputs_test_" + std::to_string(getpid()));
    const CommandRun render = RunDrogue("render --scenario smoke --out " + Data());
    ASSERT_EQ(render.exit_code, 0) << render.err;
    const CommandRun track = RunDrogue("track " + Data());
    ASSERT_EQ(track.exit_code, 0) << track.err;
    reference_ = Lines(track.out);
    ASSERT_EQ(reference_.size(), 2u);
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static std::string Data() { return (dir_ / "data").string(); }
  static std::string Calib() { return (dir_ / "data" / "calib.yaml").string(); }
  static std::string Path(const std::string& name) { return (dir_ / name).string(); }
  static std::string Frame(const std::string& side, int id) {
    return (dir_ / "data" / side / cv::format("%06d.png", id)).string();
  }
  static fs::path dir_;
  static std::vector<nlohmann::json> reference_;
};
fs::path TrackInputs::dir_;
std::vector<nlohmann::json> TrackInputs::reference_;

TEST_F(TrackInputs, OverlayVideoHasEveryFrameWithTheRedDotAtTheReportedCenter) {
  const CommandRun run = RunDrogue("track " + Data() + " --overlay " + Path("overlay.avi"));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::vector<nlohmann::json> lines = Lines(run.out);
  cv::VideoCapture video(Path("overlay.avi"));
  ASSERT_TRUE(video.isOpened());
  std::size_t count = 0;
  for (cv::Mat image; video.read(image); ++count) {
    ASSERT_LT(count, lines.size());
    ASSERT_EQ(lines[count]["status"], "ok") << lines[count];
    const cv::Point center(cvRound(lines[count]["center_px"][0].get<double>()),
                           cvRound(lines[count]["center_px"][1].get<double>()));
    const cv::Vec3b bgr = image.at<cv::Vec3b>(center);
    EXPECT_GE(bgr[2], 255 - kVideoColorTolerance) << "frame " << count;
    EXPECT_LE(bgr[1], kVideoColorTolerance) << "frame " << count;
    EXPECT_LE(bgr[0], kVideoColorTolerance) << "frame " << count;
  }
  EXPECT_EQ(count, lines.size());
}

TEST_F(TrackInputs, OverlayPngsMarkTheCenterExactlyAndALostFrameWithARedBorder) {
  // A copy of the dataset whose frame 1 has no right image: lost.
  const fs::path copy = Path("one_sided");
  fs::copy(Data(), copy, fs::copy_options::recursive);
  fs::remove(copy / "right" / "000001.png");
  const CommandRun run =
      RunDrogue("track " + copy.string() + " --overlay " + Path("overlay_pngs"));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::vector<nlohmann::json> lines = Lines(run.out);
  ASSERT_EQ(lines.size(), 2u);
  ASSERT_EQ(lines[0]["status"], "ok");
  ASSERT_EQ(lines[1]["status"], "lost");
  const cv::Mat ok = cv::imread(Path("overlay_pngs/000000.png"));
  const cv::Mat lost = cv::imread(Path("overlay_pngs/000001.png"));
  ASSERT_FALSE(ok.empty());
  ASSERT_FALSE(lost.empty());
  const cv::Point center(cvRound(lines[0]["center_px"][0].get<double>()),
                         cvRound(lines[0]["center_px"][1].get<double>()));
  EXPECT_EQ(ok.at<cv::Vec3b>(center), cv::Vec3b(0, 0, 255));
  EXPECT_NE(ok.at<cv::Vec3b>(ok.rows - 2, ok.cols / 2), cv::Vec3b(0, 0, 255));
  EXPECT_EQ(lost.at<cv::Vec3b>(lost.rows - 2, lost.cols / 2), cv::Vec3b(0, 0, 255));
}

TEST_F(TrackInputs, EurocLayoutIsPairedByTimestampAndCarriesIt) {
  const fs::path euroc = Path("euroc");
  for (int cam = 0; cam < 2; ++cam) {
    const fs::path folder = euroc / "mav0" / ("cam" + std::to_string(cam));
    fs::create_directories(folder / "data");
    std::ofstream csv(folder / "data.csv");
    csv << "#timestamp [ns],filename\r\n";
    for (int id = 0; id < 2; ++id) {
      const std::string name = std::to_string(kFirstTimestampNs + id * kFramePeriodNs) + ".png";
      fs::copy_file(Frame(cam == 0 ? "left" : "right", id), folder / "data" / name);
      csv << kFirstTimestampNs + id * kFramePeriodNs << "," << name << "\r\n";
    }
    if (cam == 0) {  // a left image without a right partner
      const std::string name = std::to_string(kFirstTimestampNs + 7) + ".png";
      fs::copy_file(Frame("left", 0), folder / "data" / name);
      csv << kFirstTimestampNs + 7 << "," << name << "\r\n";
    }
  }
  const CommandRun run = RunDrogue("track " + euroc.string() + " --calib " + Calib());
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.err.find("1 without a partner at the same timestamp (1403636579763555591 ns)"),
            std::string::npos)
      << run.err;
  const std::vector<nlohmann::json> lines = Lines(run.out);
  ASSERT_EQ(lines.size(), 2u);
  for (int id = 0; id < 2; ++id) {
    EXPECT_EQ(lines[id]["frame"], id);
    EXPECT_EQ(lines[id]["timestamp_ns"].get<long long>(), kFirstTimestampNs + id * kFramePeriodNs);
    ASSERT_EQ(lines[id]["status"], reference_[id]["status"]);
    EXPECT_NEAR(lines[id]["center_px"][0].get<double>(),
                reference_[id]["center_px"][0].get<double>(), kSameTolerancePx);
  }
  const CommandRun no_calib = RunDrogue("track " + euroc.string());
  EXPECT_EQ(no_calib.exit_code, 2);
  EXPECT_NE(no_calib.err.find("needs --calib"), std::string::npos) << no_calib.err;
}

TEST_F(TrackInputs, TwoGlobsArePairedBySortedNameAndGiveTheDatasetsResults) {
  const CommandRun run = RunDrogue("track --calib " + Calib() + " --left-glob '" + Data() +
                                   "/left/*.png' --right-glob '" + Data() + "/right/*.png'");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::vector<nlohmann::json> lines = Lines(run.out);
  ASSERT_EQ(lines.size(), 2u);
  for (int id = 0; id < 2; ++id) {
    ASSERT_EQ(lines[id]["status"], reference_[id]["status"]);
    EXPECT_NEAR(lines[id]["center_px"][1].get<double>(),
                reference_[id]["center_px"][1].get<double>(), kSameTolerancePx);
  }
  const CommandRun none = RunDrogue("track --calib " + Calib() + " --left-glob '" + Data() +
                                    "/nothing*.png' --right-glob '" + Data() + "/right/*.png'");
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_NE(none.err.find("--left-glob"), std::string::npos) << none.err;
}

TEST_F(TrackInputs, RealtimePlaysAVideoAsIfLiveAndReportsLatencyAndDrops) {
  // 10 frames (the two smoke frames, alternating) in two MJPG videos.
  constexpr int kFrames = 10;
  for (const char* side : {"left", "right"}) {
    const cv::Mat first = cv::imread(Frame(side, 0));
    const cv::Mat second = cv::imread(Frame(side, 1));
    cv::VideoWriter writer(Path(std::string(side) + ".avi"), cv::CAP_FFMPEG,
                           cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10, first.size());
    ASSERT_TRUE(writer.isOpened());
    for (int i = 0; i < kFrames; ++i) writer.write(i % 2 ? second : first);
  }
  const CommandRun run =
      RunDrogue("track --calib " + Calib() + " --left-video " + Path("left.avi") +
                " --right-video " + Path("right.avi") + " --realtime --play-fps 100");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::vector<nlohmann::json> lines = Lines(run.out);
  ASSERT_FALSE(lines.empty());
  for (std::size_t i = 0; i < lines.size(); ++i) {
    EXPECT_GE(lines[i]["latency_ms"].get<double>(), 0) << lines[i];
    if (i > 0) {
      EXPECT_GT(lines[i]["frame"], lines[i - 1]["frame"]);
    }
  }
  std::smatch dropped;
  ASSERT_TRUE(std::regex_search(run.err, dropped, std::regex("(\\d+) dropped"))) << run.err;
  EXPECT_EQ(static_cast<int>(lines.size()) + std::stoi(dropped[1]), kFrames) << run.err;
  EXPECT_NE(run.err.find("latency"), std::string::npos) << run.err;
}

TEST_F(TrackInputs, ALiveInputThatCannotBeOpenedIsOneErrorLine) {
  const CommandRun camera =
      RunDrogue("track --calib " + Calib() + " --left-video 1000 --right-video 1001");
  EXPECT_EQ(camera.exit_code, 2);
  EXPECT_EQ(camera.err, "drogue: error: 1000: cannot open camera device 1000\n");
  const CommandRun pipeline = RunDrogue("track --calib " + Calib() +
                                        " --left-video 'nosuchelement ! appsink' --right-video x");
  EXPECT_EQ(pipeline.exit_code, 2);
  EXPECT_EQ(pipeline.err,
            "drogue: error: 'nosuchelement ! appsink': cannot open the GStreamer pipeline\n");
}

}  // namespace
