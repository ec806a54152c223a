#include "drogue/center/ring_edges.h"

#include <algorithm>
#include <limits>

namespace drogue {

RingEdges RingEdgesFromFit(const DoubleGaussian& model, double k) {
  return {model.mean1 - k * model.sigma1, model.mean1 + k * model.sigma1,
          model.mean2 - k * model.sigma2, model.mean2 + k * model.sigma2};
}

std::optional<RingEdges> RingEdgesFromSamples(const std::vector<cv::Point2d>& samples,
                                              double split) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  RingEdges edges{kInf, -kInf, kInf, -kInf};
  for (const auto& s : samples) {
    if (s.y == 0) continue;
    if (s.x < split) {
      edges.e1 = std::min(edges.e1, s.x);
      edges.e2 = std::max(edges.e2, s.x);
    } else {
      edges.e3 = std::min(edges.e3, s.x);
      edges.e4 = std::max(edges.e4, s.x);
    }
  }
  if (edges.e1 == kInf || edges.e3 == kInf) return std::nullopt;
  return edges;
}

}  // namespace drogue
