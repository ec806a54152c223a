#include "drogue/center/methods.h"

#include "drogue/util/error.h"

namespace drogue {

const std::vector<std::string>& CenterMethodNames() {
  static const std::vector<std::string> names = {"box",   "ellipse",        "paper-eq2",
                                                 "paper", "paper-mirrored", "paper-midpoint",
                                                 "stereo-model"};
  return names;
}

void CenterOptions::Check() const {
  ellipse.Check();
  paper.Check();
  stereo_model.Check();
}

std::unique_ptr<CenterEstimator> CreateCenterEstimator(const std::string& method,
                                                       const CenterOptions& options) {
  options.Check();
  using Weighting = PaperCenterOptions::Weighting;
  auto paper = [&](Weighting weighting, bool stage3) {
    PaperCenterOptions o = options.paper;
    o.weighting = weighting;
    o.stage3 = stage3;
    return std::make_unique<PaperCenterEstimator>(o);
  };
  if (method == "box") return std::make_unique<BoxCenterEstimator>();
  if (method == "ellipse") return std::make_unique<EllipseCenterEstimator>(options.ellipse);
  if (method == "paper-eq2") return paper(Weighting::kPrinted, false);
  if (method == "paper") return paper(Weighting::kPrinted, true);
  if (method == "paper-mirrored") return paper(Weighting::kMirrored, true);
  if (method == "paper-midpoint") return paper(Weighting::kMidpoint, true);
  if (method == "stereo-model") return std::make_unique<StereoModelCenterEstimator>(options.stereo_model);
  std::string known;
  for (const std::string& name : CenterMethodNames()) known += (known.empty() ? "" : ", ") + name;
  throw InputError("unknown method '" + method + "' (known: " + known + ")");
}

}  // namespace drogue
