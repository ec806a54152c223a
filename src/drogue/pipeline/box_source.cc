#include "drogue/pipeline/box_source.h"

namespace drogue {

FrameResult ToFrameResult(const Locator& locator, int frame, const LocatedFrame& located) {
  FrameResult result;
  if (located.located) {
    result = locator.ToFrameResult(frame, *located.located);
    if (!located.located->success && !located.message.empty()) {
      result.message = located.message + "; " + result.message;
    }
  } else {
    result.frame = frame;
    result.method = locator.options().method;
    result.confidence = 0;
    result.message = located.message;
  }
  // Per-stage times, stage 1 first; "total" covers them all.
  double stage_one_total_ms = 0;
  for (const auto& entry : located.stage_one_ms) stage_one_total_ms += entry.second;
  result.timing_ms.insert(result.timing_ms.begin(), located.stage_one_ms.begin(),
                          located.stage_one_ms.end());
  if (!result.timing_ms.empty() && result.timing_ms.back().first == "total") {
    result.timing_ms.back().second += stage_one_total_ms;
  } else {
    result.timing_ms.emplace_back("total", stage_one_total_ms);
  }
  return result;
}

}  // namespace drogue
