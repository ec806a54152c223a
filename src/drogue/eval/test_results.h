// Results lines for the eval tests: frame `frame` of `method`, ok at `center_px` or lost
// without it.
#pragma once

#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "drogue/dataset/results.h"

namespace drogue {

inline FrameResult TestResult(int frame, const std::string& method,
                              std::optional<cv::Point2d> center_px) {
  FrameResult r;
  r.frame = frame;
  r.method = method;
  r.ok = center_px.has_value();
  r.center_px = center_px;
  return r;
}

}  // namespace drogue
