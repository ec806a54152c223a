// The four ring edges along a midline profile (paper section 2.2, X1 < X2 < X3 < X4): the
// outer and inner edge of the ring's first side, then the inner and outer edge of its
// second side, in the profile's position unit (depth-map cells from the ROI's corner).
#pragma once

#include "drogue/center/double_gaussian.h"

namespace drogue {

struct RingEdges {
  double e1 = 0;  // outer edge, first side (X1)
  double e2 = 0;  // inner edge, first side (X2)
  double e3 = 0;  // inner edge, second side (X3)
  double e4 = 0;  // outer edge, second side (X4)
};

// Half-width of a flat band in sigmas of the Gaussian with the same second moment. A band of
// width w has variance w^2/12, so the moment-matched Gaussian has sigma = w/sqrt(12) and the
// band's edges lie at mean -/+ w/2 = mean -/+ sqrt(3) sigma. The paper does not say where on
// its Gaussians it reads the edges; a side of the ring seen along a midline is such a band.
inline constexpr double kBandHalfWidthSigmas = 1.7320508075688772;  // sqrt(3)

// The same for the Gaussian least-squares fitted to a flat band (what FitDoubleGaussian
// returns on a segmented depth profile), which is wider than the moment-matched one. For the
// band [-w/2, w/2], the best amplitude leaves the objective maximizing
// s * erf(w / (2 sqrt(2) s))^2 over the sigma s; with u = w / (2 sqrt(2) s) its stationary
// point is erf(u) = (4 u / sqrt(pi)) exp(-u^2), u = 0.98994, so sigma = 0.35715 w and the
// band's edges lie at mean -/+ sqrt(2) u sigma = 1.39999 sigma. With kBandHalfWidthSigmas
// instead, edges read from such a fit make each side 1.237 times too wide.
inline constexpr double kLeastSquaresBandHalfWidthSigmas = 1.3999853;

// Edges from a fitted double Gaussian: e1, e2 = mean1 -/+ k sigma1; e3, e4 = mean2 -/+ k sigma2.
RingEdges RingEdgesFromFit(const DoubleGaussian& model, double k = kBandHalfWidthSigmas);

}  // namespace drogue
