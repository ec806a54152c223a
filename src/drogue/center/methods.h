// Creating a center estimator by its method name (estimator.h lists the methods).
#pragma once

#include <memory>
#include <string>

#include "drogue/center/baselines.h"
#include "drogue/center/estimator.h"
#include "drogue/center/paper_center.h"
#include "drogue/center/stereo_model.h"

namespace drogue {

// The options of every method; each method reads its own part (the paper variants override
// `paper.weighting` and `paper.stage3` by their name).
struct CenterOptions {
  EllipseCenterOptions ellipse;
  PaperCenterOptions paper;
  StereoModelOptions stereo_model;

  void Check() const;
};

// Throws InputError for an unknown method (the message lists CenterMethodNames()).
std::unique_ptr<CenterEstimator> CreateCenterEstimator(const std::string& method,
                                                       const CenterOptions& options);

}  // namespace drogue
