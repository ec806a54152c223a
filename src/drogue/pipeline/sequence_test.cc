#include "drogue/pipeline/sequence.h"

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>
#include <unistd.h>

#include <gtest/gtest.h>

#include "drogue/pipeline/stage_one.h"
#include "drogue/sim/renderer.h"
#include "drogue/sim/sensor.h"
#include "drogue/util/error.h"

namespace drogue {
namespace {

// stereo-model's bound on a noisy render at 2 m (kNoisyTolerancePx of
// center/stereo_model_test.cc).
constexpr double kCenterTolerancePx = 0.15;

// Frames given in advance, with the paper's rig.
class FakeFrameSource : public FrameSource {
 public:
  explicit FakeFrameSource(std::vector<Dataset::Frame> frames) : frames_(std::move(frames)) {}
  const StereoRig& rig() const override { return rig_; }
  int num_frames() const override { return static_cast<int>(frames_.size()); }
  bool Next(Dataset::Frame& frame) override {
    if (next_ == frames_.size()) return false;
    frame = frames_[next_++];
    return true;
  }

 private:
  StereoRig rig_ = PaperRig();
  std::vector<Dataset::Frame> frames_;
  std::size_t next_ = 0;
};

struct RenderedFrame {
  Dataset::Frame frame;
  GroundTruthRow truth;
};

// Frame `id`: the drogue facing the rig with its rim center at `rim_center_in_left_mm`.
RenderedFrame Render(int id, const cv::Vec3d& rim_center_in_left_mm) {
  const StereoFrame stereo =
      RenderStereo(RenderOptions{}, PaperRig(), DrogueModel{}, FacingPose(rim_center_in_left_mm),
                   MakeBackground(BackgroundOptions{}));
  EXPECT_TRUE(stereo.ground_truth && stereo.inside_images);
  RenderedFrame out;
  out.frame.id = id;
  out.frame.left = ApplySensor(SensorOptions{}, stereo.left_radiance, Camera::kLeft, 3, id);
  out.frame.right = ApplySensor(SensorOptions{}, stereo.right_radiance, Camera::kRight, 3, id);
  out.truth = *stereo.ground_truth;
  return out;
}

// A frame of uniform gray: nothing for the detector to find.
Dataset::Frame EmptyFrame(int id) {
  const cv::Size size = PaperRig().image_size;
  return {id, cv::Mat(size, CV_8UC1, cv::Scalar(128)), cv::Mat(size, CV_8UC1, cv::Scalar(128)), "", {}, {}};
}

bool HasStage(const FrameResult& result, const std::string& stage) {
  for (const auto& entry : result.timing_ms) {
    if (entry.first == stage) return true;
  }
  return false;
}

struct SequenceRun {
  SequenceSummary summary;
  std::vector<FrameResult> results;
  std::vector<SequenceProgress> progress;
};

// RunSequence with stage 1 by StageOne (default options), its lines read back.
SequenceRun RunStageOne(std::vector<Dataset::Frame> frames) {
  FakeFrameSource source(std::move(frames));
  StageOne stage_one(StageOneOptions{});
  const std::filesystem::path path = std::filesystem::temp_directory_path() /
                                     ("drogue_sequence_test_" + std::to_string(getpid()) + ".jsonl");
  SequenceRun run;
  {
    ResultsWriter writer(path.string());
    run.summary = RunSequence(SequenceOptions{}, source, stage_one, writer,
                              [&](const SequenceProgress& p) { run.progress.push_back(p); });
    writer.Commit();
  }
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) run.results.push_back(ParseJsonLine(line));
  std::filesystem::remove(path);
  return run;
}

TEST(RunSequence, ADetectorMissIsLostWithTheDetectorsReason) {
  const SequenceRun run = RunStageOne({EmptyFrame(0)});
  ASSERT_EQ(run.results.size(), 1u);
  const FrameResult& r = run.results[0];
  EXPECT_EQ(r.frame, 0);
  EXPECT_FALSE(r.ok);
  EXPECT_FALSE(r.center_px);
  EXPECT_EQ(r.message, "detect: no window passed score_threshold");
  EXPECT_EQ(r.method, "stereo-model");
  EXPECT_TRUE(HasStage(r, "detect"));
  EXPECT_EQ(run.summary.frames, 1);
  EXPECT_EQ(run.summary.lost, 1);
  EXPECT_EQ(run.summary.detections, 1);
}

TEST(RunSequence, AnUnreadableFrameIsLostWithItsReasonAndTheRunGoesOn) {
  Dataset::Frame unreadable;
  unreadable.id = 0;
  unreadable.error = "left/000000.png: missing";
  const SequenceRun run = RunStageOne({unreadable, EmptyFrame(1)});
  ASSERT_EQ(run.results.size(), 2u);
  EXPECT_EQ(run.results[0].frame, 0);
  EXPECT_FALSE(run.results[0].ok);
  EXPECT_EQ(run.results[0].message, "left/000000.png: missing");
  EXPECT_TRUE(run.results[0].timing_ms.empty());
  // The next frame is run: the detector looks at it.
  EXPECT_EQ(run.results[1].frame, 1);
  EXPECT_EQ(run.results[1].message, "detect: no window passed score_threshold");
  EXPECT_EQ(run.summary.unreadable, 1);
  EXPECT_EQ(run.summary.lost, 2);
  EXPECT_EQ(run.summary.detections, 1);
  ASSERT_EQ(run.progress.size(), 2u);
  EXPECT_EQ(run.progress[0].unreadable, "left/000000.png: missing");
  EXPECT_EQ(run.progress[0].total, 2);
  EXPECT_EQ(run.progress[1].unreadable, "");
  EXPECT_EQ(run.progress[1].done, 2);
}

TEST(RunSequence, ATrackerLossIsDetectedAgainInTheSameFrame) {
  // Frames 0 and 1 at one place; in frame 2 the drogue is 300 mm right and 400 mm up, far
  // beyond the KCF search window around the tracked box.
  const RenderedFrame here = Render(0, {-150, 150, 2000});
  RenderedFrame again = here;
  again.frame.id = 1;
  const RenderedFrame there = Render(2, {150, -250, 2000});
  const SequenceRun run = RunStageOne({here.frame, again.frame, there.frame});
  ASSERT_EQ(run.results.size(), 3u);
  const std::vector<GroundTruthRow> truth = {here.truth, here.truth, there.truth};
  for (int i = 0; i < 3; ++i) {
    const FrameResult& r = run.results[i];
    ASSERT_TRUE(r.ok) << "frame " << i << ": " << r.message;
    EXPECT_NEAR(r.center_px->x, truth[i].center_px.x, kCenterTolerancePx) << "frame " << i;
    EXPECT_NEAR(r.center_px->y, truth[i].center_px.y, kCenterTolerancePx) << "frame " << i;
  }
  // Frame 0 detects; frame 1 tracks; frame 2 tracks, loses the drogue and detects again.
  EXPECT_TRUE(HasStage(run.results[0], "detect"));
  EXPECT_FALSE(HasStage(run.results[0], "track"));
  EXPECT_TRUE(HasStage(run.results[1], "track"));
  EXPECT_FALSE(HasStage(run.results[1], "detect"));
  EXPECT_TRUE(HasStage(run.results[2], "track"));
  EXPECT_TRUE(HasStage(run.results[2], "detect"));
  EXPECT_EQ(run.summary.detections, 2);
  EXPECT_EQ(run.summary.lost, 0);
}

TEST(DatasetSource, PlaysTheDatasetLoopsTimesWithTheFrameNumbersRepeating) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("drogue_sequence_test_loop_" + std::to_string(getpid()));
  const StereoRig rig = SmallPaperRig({64, 48});
  {
    DatasetWriter writer(dir.string(), rig);
    for (int id : {4, 7}) {
      writer.Add(id, cv::Mat(rig.image_size, CV_8UC1, cv::Scalar(id)),
                 cv::Mat(rig.image_size, CV_8UC1, cv::Scalar(id + 100)), std::nullopt);
    }
    writer.Finish();
  }
  const Dataset dataset = Dataset::Open(dir.string());
  DatasetSource source(dataset, 3);
  EXPECT_EQ(source.num_frames(), 6);
  std::vector<int> ids;
  for (Dataset::Frame frame; source.Next(frame);) {
    ids.push_back(frame.id);
    EXPECT_EQ(frame.left.at<std::uint8_t>(0, 0), frame.id);
    EXPECT_EQ(frame.right.at<std::uint8_t>(0, 0), frame.id + 100);
  }
  EXPECT_EQ(ids, (std::vector<int>{4, 7, 4, 7, 4, 7}));
  EXPECT_THROW(DatasetSource(dataset, 0), InputError);
  EXPECT_THROW(DatasetSource(dataset, 1 << 30), InputError);  // 2^31 frames: beyond an int
  std::filesystem::remove_all(dir);
}

// A dataset of `count` small frames, frame i's pixels i (left) and i + 100 (right), frame
// `broken`'s right image a file that is no image; removed with the object.
class SmallDataset {
 public:
  SmallDataset(int count, int broken)
      : dir_(std::filesystem::temp_directory_path() /
             ("drogue_sequence_test_prefetch_" + std::to_string(getpid()))) {
    const StereoRig rig = SmallPaperRig({64, 48});
    DatasetWriter writer(dir_.string(), rig);
    for (int id = 0; id < count; ++id) {
      writer.Add(id, cv::Mat(rig.image_size, CV_8UC1, cv::Scalar(id)),
                 cv::Mat(rig.image_size, CV_8UC1, cv::Scalar(id + 100)), std::nullopt);
    }
    writer.Finish();
    std::ofstream(FramePath(dir_.string(), "right", broken)) << "not a png";
  }
  ~SmallDataset() { std::filesystem::remove_all(dir_); }
  std::string dir() const { return dir_.string(); }

 private:
  std::filesystem::path dir_;
};

std::vector<Dataset::Frame> ReadAll(FrameSource& source) {
  std::vector<Dataset::Frame> frames;
  for (Dataset::Frame frame; source.Next(frame);) frames.push_back(frame);
  return frames;
}

bool SamePixels(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0;
}

TEST(PrefetchSource, DeliversTheSourcesFramesInOrderWithTheUnreadableOneAsItsOneError) {
  constexpr int kFrames = 7;
  constexpr int kBroken = 3;
  const SmallDataset files(kFrames, kBroken);
  const Dataset dataset = Dataset::Open(files.dir());
  DatasetSource plain_source(dataset, 2);
  const std::vector<Dataset::Frame> plain = ReadAll(plain_source);
  ASSERT_EQ(plain.size(), 2u * kFrames);
  for (int depth : {1, 2, 5}) {
    DatasetSource source(dataset, 2);
    PrefetchSource prefetch(source, depth);
    EXPECT_EQ(prefetch.num_frames(), 2 * kFrames);
    const std::vector<Dataset::Frame> frames = ReadAll(prefetch);
    ASSERT_EQ(frames.size(), plain.size()) << "depth " << depth;
    for (std::size_t i = 0; i < frames.size(); ++i) {
      EXPECT_EQ(frames[i].id, plain[i].id) << "depth " << depth << ", frame " << i;
      EXPECT_EQ(frames[i].error, plain[i].error) << "depth " << depth << ", frame " << i;
      EXPECT_EQ(frames[i].error.empty(), frames[i].id != kBroken);
      EXPECT_TRUE(SamePixels(frames[i].left, plain[i].left)) << "frame " << i;
      EXPECT_TRUE(SamePixels(frames[i].right, plain[i].right)) << "frame " << i;
      EXPECT_TRUE(frames[i].captured.has_value());
      if (i > 0) {
        EXPECT_GE(*frames[i].captured, *frames[i - 1].captured);
      }
    }
  }
  EXPECT_THROW(PrefetchSource(plain_source, 0), InputError);
}

// Frames 0, 1, ... of 8x8 px without end; Next() throws at frame `throw_at` (-1: never).
class EndlessSource : public FrameSource {
 public:
  explicit EndlessSource(int throw_at) : throw_at_(throw_at) { rig_.image_size = {8, 8}; }
  const StereoRig& rig() const override { return rig_; }
  int num_frames() const override { return -1; }
  bool Next(Dataset::Frame& frame) override {
    if (next_ == throw_at_) throw InputError("frame " + std::to_string(next_) + ": broken");
    frame = {};
    frame.id = next_++;
    frame.left = frame.right = cv::Mat::zeros(8, 8, CV_8UC1);
    return true;
  }
  int read() const { return next_; }

 private:
  StereoRig rig_;
  int throw_at_;
  std::atomic<int> next_ = 0;  // read by the test while the reader reads
};

TEST(PrefetchSource, StopsWhenDestroyedBeforeTheEndAndReadsAtMostDepthFramesAhead) {
  EndlessSource source(-1);
  {
    PrefetchSource prefetch(source, 2);
    Dataset::Frame frame;
    ASSERT_TRUE(prefetch.Next(frame));
    EXPECT_EQ(frame.id, 0);
    // Frame 0 taken, 1 and 2 waiting (a loaded machine may take a while to read them).
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    while (source.read() < 3 && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    // The reader waits for room now, instead of reading frame 3.
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    // A consumer that stops early (an exception in the pipeline) destroys the prefetcher
    // while its reader waits: the destructor returns.
  }
  EXPECT_EQ(source.read(), 3);
}

TEST(PrefetchSource, ASourceExceptionComesOutOfNextAfterTheFramesBeforeIt) {
  EndlessSource source(2);
  PrefetchSource prefetch(source, 1);
  Dataset::Frame frame;
  ASSERT_TRUE(prefetch.Next(frame));
  EXPECT_EQ(frame.id, 0);
  ASSERT_TRUE(prefetch.Next(frame));
  EXPECT_EQ(frame.id, 1);
  EXPECT_THROW(prefetch.Next(frame), InputError);
  EXPECT_FALSE(prefetch.Next(frame));  // the stream has ended
}

TEST(StageTimes, SummarizesEachStageInPipelineOrder) {
  StageTimes times;
  times.Add({{"center", 1}, {"detect", 2}, {"total", 3}});
  times.Add({{"segment", 5}, {"track", 4}, {"center", 3}, {"total", 9}});
  const auto summary = times.Summary();
  std::vector<std::string> stages;
  for (const auto& entry : summary) stages.push_back(entry.first);
  EXPECT_EQ(stages, (std::vector<std::string>{"detect", "track", "center", "segment", "total"}));
  // Median and 95th percentile interpolate between the samples (util/statistics.h).
  EXPECT_DOUBLE_EQ(summary[2].second.median_ms, 2);
  EXPECT_DOUBLE_EQ(summary[2].second.p95_ms, 1 + 0.95 * 2);
  EXPECT_DOUBLE_EQ(summary[4].second.median_ms, 6);
}

}  // namespace
}  // namespace drogue
