// The sequence runner: the whole pipeline over a stream of stereo frames (a dataset
// directory or two videos), one results line per frame.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/videoio.hpp>

#include "drogue/dataset/dataset.h"
#include "drogue/dataset/results.h"
#include "drogue/pipeline/locator.h"
#include "drogue/pipeline/stage_one.h"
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
  // Ground truth of a frame, where the source has it.
  virtual std::optional<GroundTruthRow> GroundTruthFor(int id) const = 0;
};

// The frames of a dataset directory, in frame order.
class DatasetSource : public FrameSource {
 public:
  explicit DatasetSource(const Dataset& dataset) : dataset_(dataset) {}
  const StereoRig& rig() const override { return dataset_.rig(); }
  int num_frames() const override { return dataset_.num_frames(); }
  bool Next(Dataset::Frame& frame) override;
  std::optional<GroundTruthRow> GroundTruthFor(int id) const override {
    return dataset_.GroundTruthFor(id);
  }

 private:
  const Dataset& dataset_;
  std::size_t next_ = 0;
};

// Two synchronized videos (cv::VideoCapture), frames numbered from 0, converted to gray.
// Throws InputError naming the file when a video cannot be opened. The stream ends when
// either video ends (a length difference is reported by `length_message`).
class VideoPairSource : public FrameSource {
 public:
  VideoPairSource(const StereoRig& rig, const std::string& left_path,
                  const std::string& right_path);
  const StereoRig& rig() const override { return rig_; }
  int num_frames() const override { return num_frames_; }
  bool Next(Dataset::Frame& frame) override;
  std::optional<GroundTruthRow> GroundTruthFor(int) const override { return std::nullopt; }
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

struct SequenceOptions {
  LocateOptions locate;
  StageOneOptions stage_one;
  // Stage 1 replaced by a box around the ground-truth drogue (pipeline/groundtruth_box.h):
  // runs stages 2-3 alone. Needs ground truth.
  bool box_from_groundtruth = false;
  double groundtruth_outline_diameter_mm = 240;  // of that box's circle, mm
  double groundtruth_depth_mm = 120;             // rim plane to center, mm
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

struct SequenceSummary {
  int frames = 0;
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
};

// Runs the pipeline on every frame of `source`, writing one line per frame to `writer` (a
// frame that cannot be read is written as lost with the reason, and the run goes on);
// `on_frame` is called after each frame.
SequenceSummary RunSequence(const SequenceOptions& options, FrameSource& source,
                            ResultsWriter& writer,
                            const std::function<void(const SequenceProgress&)>& on_frame = {});

}  // namespace drogue
