// The sequence runner: the pipeline over every frame of a dataset, one results line each.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "drogue/dataset/dataset.h"
#include "drogue/dataset/results.h"
#include "drogue/pipeline/locator.h"

namespace drogue {

struct SequenceOptions {
  LocateOptions locate;
  // Stage 1 replaced by a box around the ground-truth drogue (pipeline/groundtruth_box.h):
  // runs stages 2-3 alone. Needs DIR/groundtruth.csv.
  bool box_from_groundtruth = false;
  double groundtruth_outline_diameter_mm = 240;  // of that box's circle, mm
  double groundtruth_depth_mm = 120;             // rim plane to center, mm

  void Check() const;
};

struct StageTiming {
  double median_ms = 0;
  double p95_ms = 0;
};

struct SequenceSummary {
  int frames = 0;
  int lost = 0;              // status "lost" (including skipped frames)
  int skipped = 0;           // frames that could not be read
  std::vector<std::pair<std::string, StageTiming>> timing;  // per stage, pipeline order
};

// Runs the pipeline on every frame of `dataset`, in frame order, writing one line per frame
// to `writer` (a frame that cannot be read is written as lost with the reason, and the run
// goes on); `on_frame(done, total)` reports progress. Throws InputError for options that
// need what the dataset lacks (ground truth).
SequenceSummary RunSequence(const SequenceOptions& options, const Dataset& dataset,
                            ResultsWriter& writer,
                            const std::function<void(int, int)>& on_frame = {});

// Median and 95th percentile (linear interpolation between order statistics).
StageTiming SummarizeTimes(std::vector<double> times_ms);

}  // namespace drogue
