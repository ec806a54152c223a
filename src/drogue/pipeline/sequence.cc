#include "drogue/pipeline/sequence.h"

#include <algorithm>

#include <opencv2/imgproc.hpp>

#include "drogue/camera/calibration_io.h"
#include "drogue/pipeline/groundtruth_box.h"
#include "drogue/util/error.h"
#include "drogue/util/statistics.h"
#include "drogue/util/timer.h"

namespace drogue {
namespace {

// Median and 95th percentile; zeros for no times.
StageTiming SummarizeTimes(const std::vector<double>& times_ms) {
  if (times_ms.empty()) return {};
  return {Percentile(times_ms, 50), Percentile(times_ms, 95)};
}

// The time of a located frame's stages ("total"), ms.
double TotalMs(const LocateResult& located) {
  return located.timing_ms.empty() ? 0 : located.timing_ms.back().second;
}

// Stage 1 and stages 2-3 of one frame (pipeline/stage_one.h): the tracked box first, with
// the last frame's depth as the hint that narrows the right ROI (LocateOptions); when it
// holds no drogue, or nothing is tracked, the detector's candidates in turn (no hint) until
// one is verified. Returns the located result of the box taken, or of the last box tried (then not
// a success); none when there was no box at all. Stage-1 times go to `stage_ms` (failed
// attempts of stages 2-3 as "retry"), what went wrong to `message`.
std::optional<LocateResult> LocateWithStageOne(const Locator& locator, StageOne& stage_one,
                                               const Dataset::Frame& frame,
                                               const std::optional<double>& depth_hint_mm,
                                               std::vector<std::pair<std::string, double>>* stage_ms,
                                               std::string* message, int* detections) {
  auto note = [&](const std::string& part) {
    if (!part.empty()) *message += (message->empty() ? "" : "; ") + part;
  };
  double retry_ms = 0;
  auto finish = [&](std::optional<LocateResult> located) {
    if (retry_ms > 0) stage_ms->emplace_back("retry", retry_ms);
    return located;
  };
  const TrackStep tracked = stage_one.Track(frame.left);
  if (tracked.ms > 0) stage_ms->emplace_back("track", tracked.ms);
  note(tracked.message);
  std::optional<LocateResult> located;
  if (tracked.box_full_px) {
    located = locator.Locate(frame.left, frame.right, *tracked.box_full_px, depth_hint_mm);
    if (located->success) {
      note(stage_one.Found(frame.left, *tracked.box_full_px, located->center.outline_box_px));
      return finish(std::move(located));
    }
    stage_one.Lost();
    retry_ms += TotalMs(*located);
    note("tracked box: " + located->message);
  }
  const DetectStep detected = stage_one.Detect(frame.left);
  ++*detections;
  stage_ms->emplace_back("detect", detected.ms);
  note(detected.message);
  for (const Candidate& candidate : detected.candidates) {
    if (located) retry_ms += TotalMs(*located);
    located = locator.Locate(frame.left, frame.right, candidate.box_full_px);
    if (stage_one.Verifies(candidate, located->success, located->center.confidence)) {
      note(stage_one.Found(frame.left, candidate.box_full_px, located->center.outline_box_px));
      return finish(std::move(located));
    }
    if (located->success) {  // a weak candidate that stages 2-3 are not sure enough of
      located->success = false;
      located->message = "weak detection (score " + cv::format("%.1f", candidate.score) +
                         ") not confirmed: confidence " +
                         cv::format("%.2f", located->center.confidence);
    }
  }
  return finish(std::move(located));
}

}  // namespace

bool DatasetSource::Next(Dataset::Frame& frame) {
  if (next_ >= dataset_.frame_ids().size()) return false;
  frame = dataset_.Load(dataset_.frame_ids()[next_++]);
  return true;
}

VideoPairSource::VideoPairSource(const StereoRig& rig, const std::string& left_path,
                                 const std::string& right_path)
    : rig_(rig), left_path_(left_path), right_path_(right_path) {
  CheckInput(left_.open(left_path), left_path + ": cannot open video");
  CheckInput(right_.open(right_path), right_path + ": cannot open video");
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
  cv::Mat left, right;
  const bool has_left = left_.read(left);
  const bool has_right = right_.read(right);
  if (!has_left || !has_right) return false;
  frame = {};
  frame.id = next_++;
  auto gray = [](const cv::Mat& image) {
    cv::Mat out;
    if (image.channels() == 1) return image;
    cv::cvtColor(image, out, cv::COLOR_BGR2GRAY);
    return out;
  };
  frame.left = gray(left);
  frame.right = gray(right);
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

void SequenceOptions::Check() const {
  locate.Check();
  stage_one.Check();
  filter_options.Check();
  CheckInput(groundtruth_outline_diameter_mm > 0,
             "sequence: groundtruth_outline_diameter_mm must be positive");
  CheckInput(groundtruth_depth_mm >= 0, "sequence: groundtruth_depth_mm must be non-negative");
}

SequenceSummary RunSequence(const SequenceOptions& options, FrameSource& source,
                            ResultsWriter& writer,
                            const std::function<void(const SequenceProgress&)>& on_frame) {
  options.Check();
  const Locator locator(options.locate, source.rig());
  std::unique_ptr<StageOne> stage_one;
  if (!options.box_from_groundtruth) stage_one = std::make_unique<StageOne>(options.stage_one);
  const cv::Rect2d image(0, 0, source.rig().image_size.width, source.rig().image_size.height);
  std::optional<TemporalFilter> filter;
  if (options.filter) filter.emplace(options.filter_options);
  SequenceSummary summary;
  std::vector<std::pair<std::string, std::vector<double>>> times;
  auto record = [&](const std::string& stage, double ms) {
    auto it = std::find_if(times.begin(), times.end(),
                           [&](const auto& entry) { return entry.first == stage; });
    if (it == times.end()) it = times.insert(times.end(), {stage, {}});
    it->second.push_back(ms);
  };
  std::optional<double> depth_hint_mm;  // the last frame's center depth, while it is found
  Dataset::Frame frame;
  while (source.Next(frame)) {
    FrameResult result;
    result.frame = frame.id;
    result.method = options.locate.method;
    if (!frame.error.empty()) {
      result.message = frame.error;
      ++summary.unreadable;
    } else {
      // Stage 1: the box, from the ground truth or from detection and tracking.
      std::optional<LocateResult> located;
      std::vector<std::pair<std::string, double>> stage_one_ms;
      std::string stage_one_message;
      if (options.box_from_groundtruth) {
        const std::optional<GroundTruthRow> truth = source.GroundTruthFor(frame.id);
        const cv::Rect2d box =
            truth ? GroundTruthBox(source.rig(), *truth, options.groundtruth_outline_diameter_mm,
                                   options.groundtruth_depth_mm) & image
                  : cv::Rect2d();
        if (box.area() > 0) {
          located = locator.Locate(frame.left, frame.right, box);
        } else {
          stage_one_message = "frame " + std::to_string(frame.id) + ": no ground truth for the box";
        }
      } else {
        located = LocateWithStageOne(locator, *stage_one, frame, depth_hint_mm, &stage_one_ms,
                                     &stage_one_message, &summary.detections);
      }
      result.message = stage_one_message;
      depth_hint_mm.reset();
      if (located && located->success && located->center.center_in_left_mm) {
        depth_hint_mm = located->center.center_in_left_mm->z;
      }
      if (located) {
        result = locator.ToFrameResult(frame.id, *located);
        if (!located->success && !stage_one_message.empty()) {
          result.message = stage_one_message + "; " + result.message;
        }
        if (filter && result.ok && result.center_in_left_mm && result.axis_in_left) {
          const FilteredState state =
              filter->Update(frame.id, *result.center_in_left_mm, *result.axis_in_left);
          result.center_in_left_mm = state.center_in_left_mm;
          result.axis_in_left = state.axis_in_left;
          result.center_px = ProjectToLeft(source.rig(), {state.center_in_left_mm})[0];
          if (!state.accepted) result.message = "filter: measurement outside the gate";
        }
      }
      // Per-stage times, stage 1 first; "total" covers them all (decode excluded).
      double stage_one_total = 0;
      for (const auto& entry : stage_one_ms) stage_one_total += entry.second;
      result.timing_ms.insert(result.timing_ms.begin(), stage_one_ms.begin(), stage_one_ms.end());
      if (!result.timing_ms.empty() && result.timing_ms.back().first == "total") {
        result.timing_ms.back().second += stage_one_total;
      } else {
        result.timing_ms.emplace_back("total", stage_one_total);
      }
      for (const auto& [stage, ms] : result.timing_ms) record(stage, ms);
    }
    if (filter) result.method = options.locate.method + "+kalman";  // told apart in eval
    writer.Write(result);
    ++summary.frames;
    if (!result.ok) ++summary.lost;
    if (on_frame) on_frame({summary.frames, source.num_frames(), frame.error});
  }
  // Pipeline order: stage 1 first, "total" last, the others as first seen.
  auto rank = [](const std::string& stage) {
    return stage == "detect" ? 0 : stage == "track" ? 1 : stage == "retry" ? 2 : stage == "total" ? 4 : 3;
  };
  std::stable_sort(times.begin(), times.end(),
                   [&](const auto& a, const auto& b) { return rank(a.first) < rank(b.first); });
  for (auto& [stage, list] : times) summary.timing.emplace_back(stage, SummarizeTimes(list));
  return summary;
}

}  // namespace drogue
