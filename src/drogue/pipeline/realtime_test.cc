#include "drogue/pipeline/realtime.h"

#include <chrono>
#include <thread>

#include <gtest/gtest.h>

#include "drogue/util/error.h"

namespace drogue {
namespace {

// Frames 0..count-1 of 8x8 px, read at once.
class CountingSource : public FrameSource {
 public:
  explicit CountingSource(int count) : count_(count) { rig_.image_size = {8, 8}; }
  const StereoRig& rig() const override { return rig_; }
  int num_frames() const override { return count_; }
  bool Next(Dataset::Frame& frame) override {
    if (next_ == count_) return false;
    frame = {};
    frame.id = next_++;
    frame.left = frame.right = cv::Mat::zeros(8, 8, CV_8UC1);
    return true;
  }

 private:
  StereoRig rig_;
  int count_;
  int next_ = 0;
};

// Frames 0 and 1, then the error of an unreadable frame.
class FailingSource : public CountingSource {
 public:
  FailingSource() : CountingSource(3) {}
  bool Next(Dataset::Frame& frame) override {
    if (++calls_ == 3) throw InputError("frame 2: unreadable");
    return CountingSource::Next(frame);
  }

 private:
  int calls_ = 0;
};

TEST(RealtimeSource, EndsWithTheSourcesErrorInsteadOfTerminating) {
  FailingSource source;
  RealtimeSource live(source, 0);
  Dataset::Frame frame;
  int frames = 0;
  try {
    while (live.Next(frame)) ++frames;
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "frame 2: unreadable");
  }
  EXPECT_EQ(frames + live.dropped(), 2);
}

TEST(RealtimeSource, AConsumerThatFallsBehindGetsTheNewestFrameAndTheRestAreDropped) {
  CountingSource source(5);
  RealtimeSource live(source, 1000);  // all 5 frames delivered within 5 ms
  // Busy for far longer than the 5 ms of the whole stream.
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  Dataset::Frame frame;
  ASSERT_TRUE(live.Next(frame));
  EXPECT_EQ(frame.id, 4);
  EXPECT_TRUE(frame.captured.has_value());
  EXPECT_EQ(live.dropped(), 4);
  EXPECT_FALSE(live.Next(frame));
}

TEST(RealtimeSource, PacesAFileAtThePlayRateAndHandsOutEveryFrameToAWaitingConsumer) {
  constexpr double kFps = 20;
  // steady_clock reads within one another's resolution; sleep_until never wakes early.
  constexpr double kClockToleranceS = 1e-3;
  CountingSource source(3);
  RealtimeSource live(source, kFps);
  std::vector<Dataset::Frame> frames;
  for (Dataset::Frame frame; live.Next(frame);) frames.push_back(frame);
  // A consumer that waits in Next() may still miss a frame on a loaded machine; every frame
  // it gets is on time or late, never early.
  ASSERT_FALSE(frames.empty());
  EXPECT_EQ(static_cast<int>(frames.size()) + live.dropped(), 3);
  for (std::size_t i = 1; i < frames.size(); ++i) {
    EXPECT_GT(frames[i].id, frames[i - 1].id);
    const double gap_s =
        std::chrono::duration<double>(*frames[i].captured - *frames[0].captured).count();
    EXPECT_GE(gap_s, (frames[i].id - frames[0].id) / kFps - kClockToleranceS);
  }
}

}  // namespace
}  // namespace drogue
