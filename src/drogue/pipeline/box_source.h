// Stage 1 behind one interface: where a frame's box around the drogue comes from, with
// stages 2-3 (pipeline/locator.h) run on it. The run-time source is StageOne
// (pipeline/stage_one.h: detection and tracking, every box verified by stages 2-3); the
// evaluation replaces it by a box around the ground-truth drogue (eval/groundtruth_box.h).
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "drogue/dataset/dataset.h"
#include "drogue/dataset/results.h"
#include "drogue/pipeline/locator.h"

namespace drogue {

// Stages 1-3 of one frame.
struct LocatedFrame {
  // Stages 2-3 on the box taken, or on the last box tried (then not a success); none when
  // stage 1 had no box at all.
  std::optional<LocateResult> located;
  std::string message;  // what went wrong in stage 1 ("" when nothing did)
  std::vector<std::pair<std::string, double>> stage_one_ms;  // stage-1 parts -> ms
  bool detector_ran = false;
};

class BoxSource {
 public:
  virtual ~BoxSource() = default;
  // The box of `frame` (read without error) and stages 2-3 on it, run by `locator`.
  virtual LocatedFrame Locate(const Locator& locator, const Dataset::Frame& frame) = 0;
};

// The results line of a located frame: that of stages 2-3 (Locator::ToFrameResult), stage
// 1's message before a failure's own, stage 1's times first and added to "total"; without a
// box, a lost line with stage 1's message.
FrameResult ToFrameResult(const Locator& locator, int frame, const LocatedFrame& located);

}  // namespace drogue
