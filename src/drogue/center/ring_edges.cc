#include "drogue/center/ring_edges.h"

namespace drogue {

RingEdges RingEdgesFromFit(const DoubleGaussian& model, double k) {
  return {model.mean1 - k * model.sigma1, model.mean1 + k * model.sigma1,
          model.mean2 - k * model.sigma2, model.mean2 + k * model.sigma2};
}

}  // namespace drogue
