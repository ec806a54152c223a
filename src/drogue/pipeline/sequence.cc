#include "drogue/pipeline/sequence.h"

#include <algorithm>
#include <chrono>
#include <future>
#include <limits>
#include <utility>

#include <opencv2/imgproc.hpp>

#include "drogue/camera/calibration_io.h"
#include "drogue/util/error.h"
#include "drogue/util/file.h"
#include "drogue/util/parse_number.h"
#include "drogue/util/statistics.h"

namespace drogue {
namespace {

constexpr long long kMaxCameraDevice = 1023;

// Median and 95th percentile; zeros for no times.
StageTiming SummarizeTimes(const std::vector<double>& times_ms) {
  if (times_ms.empty()) return {};
  return {Percentile(times_ms, 50), Percentile(times_ms, 95)};
}

// The temporal filter's step: the located frame's 3D center and axis replaced by the
// filtered ones, and the center's pixel by the filtered center's projection. Frames without
// a 3D center and axis pass unchanged.
void Filter(TemporalFilter& filter, const StereoRig& rig, FrameResult& result) {
  if (!result.ok || !result.center_in_left_mm || !result.axis_in_left) return;
  const FilteredState state =
      filter.Update(result.frame, *result.center_in_left_mm, *result.axis_in_left);
  result.center_in_left_mm = state.center_in_left_mm;
  result.axis_in_left = state.axis_in_left;
  result.center_px = ProjectToLeft(rig, {state.center_in_left_mm})[0];
  if (!state.accepted) result.message = "filter: measurement outside the gate";
}

// Opens a video file, a camera (a device number) or a GStreamer pipeline (text with '!').
void OpenVideo(cv::VideoCapture& capture, const std::string& input) {
  if (!input.empty() && input.find_first_not_of("0123456789") == std::string::npos) {
    const int device = static_cast<int>(ParseInt(input, 0, kMaxCameraDevice, input + ": camera device"));
    CheckInput(capture.open(device), input + ": cannot open camera device " + input);
  } else if (input.find('!') != std::string::npos) {
    CheckInput(capture.open(input, cv::CAP_GSTREAMER),
               "'" + input + "': cannot open the GStreamer pipeline");
  } else {
    CheckRegularFile(input, "video file");
    CheckInput(capture.open(input), input + ": cannot open video");
  }
}

}  // namespace

DatasetSource::DatasetSource(const Dataset& dataset, int loops) : dataset_(dataset) {
  const long long frames = static_cast<long long>(dataset.frame_ids().size()) * loops;
  CheckInput(loops >= 1 && frames <= std::numeric_limits<int>::max(),
             dataset.dir() + ": " + std::to_string(dataset.frame_ids().size()) +
                 " frames cannot be played " + std::to_string(loops) +
                 " times (at least once, at most 2147483647 frames in all)");
  num_frames_ = static_cast<int>(frames);
}

bool DatasetSource::Next(Dataset::Frame& frame) {
  if (next_ >= num_frames_) return false;
  frame = dataset_.Load(dataset_.frame_ids()[next_++ % dataset_.frame_ids().size()]);
  return true;
}

bool RecordingSource::Next(Dataset::Frame& frame) {
  if (next_ >= recording_.pairs.size()) return false;
  const ImagePair& pair = recording_.pairs[next_];
  frame = LoadFramePair(static_cast<int>(next_++), pair.left_path, pair.right_path, rig_);
  frame.timestamp_ns = pair.timestamp_ns;
  return true;
}

VideoPairSource::VideoPairSource(const StereoRig& rig, const std::string& left_path,
                                 const std::string& right_path)
    : rig_(rig), left_path_(left_path), right_path_(right_path) {
  OpenVideo(left_, left_path);
  OpenVideo(right_, right_path);
  const int left_count = static_cast<int>(left_.get(cv::CAP_PROP_FRAME_COUNT));
  const int right_count = static_cast<int>(right_.get(cv::CAP_PROP_FRAME_COUNT));
  if (left_count > 0 && right_count > 0) {
    num_frames_ = std::min(left_count, right_count);
    if (left_count != right_count) {
      length_message_ = left_path + " has " + std::to_string(left_count) + " frames, " +
                        right_path + " " + std::to_string(right_count) + ": the run stops at " +
                        std::to_string(num_frames_);
    }
  }
}

bool VideoPairSource::Next(Dataset::Frame& frame) {
  // The next image of `capture` in gray; false at its end.
  const auto read_gray = [](cv::VideoCapture& capture, cv::Mat& gray) {
    cv::Mat image;
    if (!capture.read(image)) return false;
    if (image.channels() == 1) {
      gray = image;
    } else {
      cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
    }
    return true;
  };
  // The two videos are decoded in parallel.
  cv::Mat left, right;
  std::future<bool> has_right =
      std::async(std::launch::async, read_gray, std::ref(right_), std::ref(right));
  const bool has_left = read_gray(left_, left);
  if (!has_right.get() || !has_left) return false;
  frame = {};
  frame.id = next_++;
  frame.left = left;
  frame.right = right;
  if (frame.left.size() != rig_.image_size || frame.right.size() != rig_.image_size) {
    frame.error = "frame " + std::to_string(frame.id) + ": video frames are " +
                  std::to_string(frame.left.cols) + "x" + std::to_string(frame.left.rows) +
                  ", the calibration is for " + std::to_string(rig_.image_size.width) + "x" +
                  std::to_string(rig_.image_size.height);
    frame.left.release();
    frame.right.release();
  }
  return true;
}

PrefetchSource::PrefetchSource(FrameSource& source, int depth) : source_(source) {
  CheckInput(depth >= 1, "prefetch depth " + std::to_string(depth) + ": must be at least 1");
  depth_ = static_cast<std::size_t>(depth);
  reader_ = std::thread([this] { Read(); });
}

PrefetchSource::~PrefetchSource() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  changed_.notify_all();
  reader_.join();
}

void PrefetchSource::Read() {
  for (bool more = true; more;) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      changed_.wait(lock, [this] { return ready_.size() < depth_ || stopping_; });
      if (stopping_) return;
    }
    Dataset::Frame frame;
    std::exception_ptr error;
    try {
      more = source_.Next(frame);
    } catch (...) {
      more = false;
      error = std::current_exception();
    }
    const std::lock_guard<std::mutex> lock(mutex_);
    if (more) {
      frame.captured = std::chrono::steady_clock::now();
      ready_.push_back(std::move(frame));
    } else {
      error_ = error;
      ended_ = true;
    }
    changed_.notify_all();
  }
}

bool PrefetchSource::Next(Dataset::Frame& frame) {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [this] { return !ready_.empty() || ended_; });
  if (ready_.empty()) {
    if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
    return false;
  }
  frame = std::move(ready_.front());
  ready_.pop_front();
  changed_.notify_all();
  return true;
}

void SequenceOptions::Check() const {
  locate.Check();
  filter_options.Check();
}

void StageTimes::Add(const std::vector<std::pair<std::string, double>>& timing_ms) {
  for (const auto& [stage, ms] : timing_ms) {
    auto it = std::find_if(times_ms_.begin(), times_ms_.end(),
                           [&](const auto& entry) { return entry.first == stage; });
    if (it == times_ms_.end()) it = times_ms_.insert(times_ms_.end(), {stage, {}});
    it->second.push_back(ms);
  }
}

std::vector<std::pair<std::string, StageTiming>> StageTimes::Summary() const {
  auto rank = [](const std::string& stage) {
    return stage == "detect" ? 0 : stage == "track" ? 1 : stage == "retry" ? 2 : stage == "total" ? 4
         : stage == "latency" ? 5 : 3;
  };
  std::vector<std::pair<std::string, std::vector<double>>> ordered = times_ms_;
  std::stable_sort(ordered.begin(), ordered.end(),
                   [&](const auto& a, const auto& b) { return rank(a.first) < rank(b.first); });
  std::vector<std::pair<std::string, StageTiming>> summary;
  for (const auto& [stage, list] : ordered) summary.emplace_back(stage, SummarizeTimes(list));
  return summary;
}

SequenceRunner::SequenceRunner(const SequenceOptions& options, const StereoRig& rig,
                               BoxSource& boxes)
    : options_(options), locator_(options.locate, rig), boxes_(boxes) {
  options_.Check();  // the locator checked options.locate already
  if (options_.filter) filter_.emplace(options_.filter_options);
}

FrameResult SequenceRunner::Process(const Dataset::Frame& frame) {
  FrameResult result;
  if (frame.error.empty()) {
    const LocatedFrame located = boxes_.Locate(locator_, frame);
    if (located.detector_ran) ++summary_.detections;
    result = ToFrameResult(locator_, frame.id, located);
    if (filter_) Filter(*filter_, locator_.rig(), result);
    times_.Add(result.timing_ms);
  } else {
    result.frame = frame.id;
    result.message = frame.error;
    ++summary_.unreadable;
  }
  result.timestamp_ns = frame.timestamp_ns;
  if (frame.captured) {
    result.latency_ms = std::chrono::duration<double, std::milli>(
                            std::chrono::steady_clock::now() - *frame.captured)
                            .count();
    times_.Add({{"latency", *result.latency_ms}});
  }
  result.method = options_.locate.method + (filter_ ? "+kalman" : "");  // told apart in eval
  ++summary_.frames;
  if (!result.ok) ++summary_.lost;
  return result;
}

SequenceSummary SequenceRunner::Summary() const {
  SequenceSummary summary = summary_;
  summary.timing = times_.Summary();
  return summary;
}

SequenceSummary RunSequence(const SequenceOptions& options, FrameSource& source,
                            BoxSource& boxes, ResultsWriter& writer,
                            const std::function<void(const SequenceProgress&)>& on_frame) {
  const auto start = std::chrono::steady_clock::now();
  SequenceRunner runner(options, source.rig(), boxes);
  Dataset::Frame frame;
  while (source.Next(frame)) {
    const FrameResult result = runner.Process(frame);
    writer.Write(result);
    if (on_frame) on_frame({runner.frames(), source.num_frames(), frame.error, &frame, &result});
  }
  SequenceSummary summary = runner.Summary();
  summary.wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace drogue
