#include "drogue/pipeline/sequence.h"

#include <algorithm>

#include "drogue/pipeline/groundtruth_box.h"
#include "drogue/util/error.h"

namespace drogue {

void SequenceOptions::Check() const {
  locate.Check();
  CheckInput(groundtruth_outline_diameter_mm > 0,
             "sequence: groundtruth_outline_diameter_mm must be positive");
  CheckInput(groundtruth_depth_mm >= 0, "sequence: groundtruth_depth_mm must be non-negative");
}

StageTiming SummarizeTimes(std::vector<double> times_ms) {
  if (times_ms.empty()) return {};
  std::sort(times_ms.begin(), times_ms.end());
  auto quantile = [&](double q) {
    const double position = q * (times_ms.size() - 1);
    const std::size_t below = static_cast<std::size_t>(position);
    const std::size_t above = std::min(below + 1, times_ms.size() - 1);
    return times_ms[below] + (position - below) * (times_ms[above] - times_ms[below]);
  };
  return {quantile(0.5), quantile(0.95)};
}

SequenceSummary RunSequence(const SequenceOptions& options, const Dataset& dataset,
                            ResultsWriter& writer, const std::function<void(int, int)>& on_frame) {
  options.Check();
  CheckInput(!options.box_from_groundtruth || !dataset.ground_truth().empty(),
             dataset.dir() + ": --box-from-groundtruth needs groundtruth.csv");
  // Stage 1 (detection and tracking) is the next step of the pipeline; until it is in,
  // the runner needs the ground-truth box.
  CheckInput(options.box_from_groundtruth,
             "sequence: detection and tracking are not available yet: use --box-from-groundtruth");
  const Locator locator(options.locate, dataset.rig());
  SequenceSummary summary;
  std::vector<std::pair<std::string, std::vector<double>>> times;
  const int total = dataset.num_frames();
  for (int id : dataset.frame_ids()) {
    const Dataset::Frame frame = dataset.Load(id);
    FrameResult result;
    result.frame = id;
    result.method = options.locate.method;
    const std::optional<GroundTruthRow> truth = dataset.GroundTruthFor(id);
    if (!frame.error.empty()) {
      result.message = frame.error;
      ++summary.skipped;
    } else if (!truth) {
      result.message = "frame " + std::to_string(id) + ": no ground truth for the box";
      ++summary.skipped;
    } else {
      const cv::Rect2d box = GroundTruthBox(dataset.rig(), *truth,
                                            options.groundtruth_outline_diameter_mm,
                                            options.groundtruth_depth_mm) &
                             cv::Rect2d(0, 0, dataset.rig().image_size.width,
                                        dataset.rig().image_size.height);
      const LocateResult located = locator.Locate(frame.left, frame.right, box);
      result = locator.ToFrameResult(id, located);
      for (const auto& [stage, ms] : located.timing_ms) {
        auto it = std::find_if(times.begin(), times.end(),
                               [&](const auto& entry) { return entry.first == stage; });
        if (it == times.end()) it = times.insert(times.end(), {stage, {}});
        it->second.push_back(ms);
      }
    }
    writer.Write(result);
    ++summary.frames;
    if (!result.ok) ++summary.lost;
    if (on_frame) on_frame(summary.frames, total);
  }
  for (auto& [stage, list] : times) summary.timing.emplace_back(stage, SummarizeTimes(list));
  return summary;
}

}  // namespace drogue
