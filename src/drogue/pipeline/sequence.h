// The sequence runner: the whole pipeline over a stream of stereo frames (a dataset
// directory or two videos), one results line per frame: a frame source, stage 1 from a box
// source (pipeline/box_source.h), stages 2-3, the optional temporal filter, per-stage times.
#pragma once

#include <condition_variable>
#include <deque>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <opencv2/videoio.hpp>

#include "drogue/dataset/dataset.h"
#include "drogue/dataset/recording.h"
#include "drogue/dataset/results.h"
#include "drogue/pipeline/box_source.h"
#include "drogue/pipeline/locator.h"
#include "drogue/pipeline/temporal_filter.h"

namespace drogue {

// A stream of stereo frames with the rig they were taken with.
class FrameSource {
 public:
  virtual ~FrameSource() = default;
  virtual const StereoRig& rig() const = 0;
  // Frames in the stream, or -1 when unknown.
  virtual int num_frames() const = 0;
  // The next frame (frame.error says why it could not be read); false at the end.
  virtual bool Next(Dataset::Frame& frame) = 0;
};

// The frames of a dataset directory, in frame order, played `loops` times (a long run from
// a short dataset; the frame numbers repeat). Throws InputError unless loops >= 1 and the
// frames played fit an int.
class DatasetSource : public FrameSource {
 public:
  explicit DatasetSource(const Dataset& dataset, int loops = 1);
  const StereoRig& rig() const override { return dataset_.rig(); }
  int num_frames() const override { return num_frames_; }
  bool Next(Dataset::Frame& frame) override;

 private:
  const Dataset& dataset_;
  int num_frames_;
  int next_ = 0;
};

// Two synchronized videos (cv::VideoCapture), frames numbered from 0, converted to gray. Each
// input is a video file, a camera device number ("0") or a GStreamer pipeline (any text with
// '!', ending in appsink). Throws InputError naming the input when it cannot be opened. The stream ends when
// either video ends (a length difference is reported by `length_message`).
class VideoPairSource : public FrameSource {
 public:
  VideoPairSource(const StereoRig& rig, const std::string& left_path,
                  const std::string& right_path);
  const StereoRig& rig() const override { return rig_; }
  int num_frames() const override { return num_frames_; }
  bool Next(Dataset::Frame& frame) override;
  // Non-empty when the two videos report different frame counts.
  const std::string& length_message() const { return length_message_; }

 private:
  StereoRig rig_;
  std::string left_path_, right_path_;
  cv::VideoCapture left_, right_;
  int num_frames_ = -1;
  int next_ = 0;
  std::string length_message_;
};

// Image pairs listed in advance (dataset/recording.h: EuRoC/ASL, two shell patterns), frame
// ids their indices, with their timestamps.
class RecordingSource : public FrameSource {
 public:
  RecordingSource(const StereoRig& rig, Recording recording)
      : rig_(rig), recording_(std::move(recording)) {}
  const StereoRig& rig() const override { return rig_; }
  int num_frames() const override { return static_cast<int>(recording_.pairs.size()); }
  bool Next(Dataset::Frame& frame) override;

 private:
  StereoRig rig_;
  Recording recording_;
  std::size_t next_ = 0;
};

// Reads `source` ahead on a thread of its own, so that the next frames are decoded while the
// pipeline works on this one: the reader reads a frame whenever fewer than `depth` wait
// (nothing is dropped; for the newest frame of a live input see pipeline/realtime.h). Frames
// come out in the source's order, each with `captured` set to the time it was ready, from
// which the runner measures its latency (which so counts the wait behind the frames before
// it). A frame the source could not read comes out with its error, as from the source itself. An exception of the source is thrown by Next() once the
// frames before it are out. Destroying the prefetcher stops and joins the reader (after the
// frame it is reading). Throws InputError unless depth >= 1.
class PrefetchSource : public FrameSource {
 public:
  PrefetchSource(FrameSource& source, int depth);
  ~PrefetchSource() override;
  PrefetchSource(const PrefetchSource&) = delete;
  PrefetchSource& operator=(const PrefetchSource&) = delete;

  const StereoRig& rig() const override { return source_.rig(); }
  int num_frames() const override { return source_.num_frames(); }
  bool Next(Dataset::Frame& frame) override;

 private:
  void Read();

  FrameSource& source_;
  std::size_t depth_ = 0;
  std::mutex mutex_;
  std::condition_variable changed_;  // a frame added or taken, the end, or stopping
  std::deque<Dataset::Frame> ready_;
  std::exception_ptr error_;  // the source's exception, after the frames in ready_
  bool ended_ = false;
  bool stopping_ = false;
  std::thread reader_;  // last: started once the members it uses exist
};

struct SequenceOptions {
  LocateOptions locate;
  // Constant-velocity Kalman filter on the 3D center and axis (methods that give 3D); the
  // results' method is then "<method>+kalman".
  bool filter = false;
  TemporalFilterOptions filter_options;

  void Check() const;
};

struct StageTiming {
  double median_ms = 0;
  double p95_ms = 0;
};

// The per-stage times of a run's frames, summarized per stage.
class StageTimes {
 public:
  // Adds one frame's times (stage -> ms).
  void Add(const std::vector<std::pair<std::string, double>>& timing_ms);
  // Median and 95th percentile per stage in pipeline order: stage 1 (detect, track, retry)
  // first, then the others in the order first seen, "total", and "latency" (realtime.h) last.
  std::vector<std::pair<std::string, StageTiming>> Summary() const;

 private:
  std::vector<std::pair<std::string, std::vector<double>>> times_ms_;
};

struct SequenceSummary {
  int frames = 0;
  double wall_s = 0;         // RunSequence: from its start to the last frame's result
  int lost = 0;              // status "lost" (including unreadable frames)
  int unreadable = 0;        // frames that could not be read
  int detections = 0;        // frames where the detector ran (first detection and re-detections)
  std::vector<std::pair<std::string, StageTiming>> timing;  // per stage, pipeline order
};

// Progress of a run, reported after every frame.
struct SequenceProgress {
  int done = 0;              // frames finished
  int total = -1;            // frames in the stream, -1 when unknown
  std::string unreadable;    // why this frame could not be read ("" when it was read)
  const Dataset::Frame* frame = nullptr;  // the frame just finished and its result
  const FrameResult* result = nullptr;
};

// The per-frame loop of RunSequence, one frame at a time: stage 1 by `boxes` (which must
// outlive the runner), stages 2-3, the temporal filter, and the run's counts and times.
class SequenceRunner {
 public:
  // Checks the options (InputError naming the field) and the rig.
  SequenceRunner(const SequenceOptions& options, const StereoRig& rig, BoxSource& boxes);

  // The results line of one frame; a frame with an error (Dataset::Frame::error) is lost
  // with it as the message.
  FrameResult Process(const Dataset::Frame& frame);
  // The frames processed so far.
  SequenceSummary Summary() const;
  int frames() const { return summary_.frames; }

  const Locator& locator() const { return locator_; }

 private:
  SequenceOptions options_;
  Locator locator_;
  BoxSource& boxes_;
  std::optional<TemporalFilter> filter_;
  SequenceSummary summary_;  // without its timing, which times_ gives
  StageTimes times_;
};

// Runs the pipeline on every frame of `source`, stage 1 by `boxes`, writing one line per
// frame to `writer` (a frame that cannot be read is written as lost with the reason, and
// the run goes on); `on_frame` is called after each frame.
SequenceSummary RunSequence(const SequenceOptions& options, FrameSource& source,
                            BoxSource& boxes, ResultsWriter& writer,
                            const std::function<void(const SequenceProgress&)>& on_frame = {});

}  // namespace drogue
