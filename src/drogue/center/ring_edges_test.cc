#include "drogue/center/ring_edges.h"

#include <cmath>

#include <gtest/gtest.h>

namespace drogue {
namespace {

TEST(RingEdgesFromFit, PutsEdgesAtSqrtThreeSigmasByDefault) {
  const DoubleGaussian model{3000, 30, 4, 2800, 70, 2, 0};
  const RingEdges edges = RingEdgesFromFit(model);
  constexpr double kTol = 1e-12;
  EXPECT_NEAR(edges.e1, 30 - 4 * std::sqrt(3.0), kTol);
  EXPECT_NEAR(edges.e2, 30 + 4 * std::sqrt(3.0), kTol);
  EXPECT_NEAR(edges.e3, 70 - 2 * std::sqrt(3.0), kTol);
  EXPECT_NEAR(edges.e4, 70 + 2 * std::sqrt(3.0), kTol);
}

TEST(RingEdgesFromFit, MomentMatchedGaussianOfAFlatBandHasTheBandsEdges) {
  // A flat band [10, 26] (width 16) has mean 18 and variance 16^2/12.
  const double sigma = 16 / std::sqrt(12.0);
  const RingEdges edges = RingEdgesFromFit({1, 18, sigma, 1, 50, sigma, 0});
  EXPECT_NEAR(edges.e1, 10, 1e-12);
  EXPECT_NEAR(edges.e2, 26, 1e-12);
}

TEST(RingEdgesFromFit, LeastSquaresConstantRecoversFlatBandEdgesFromAFit) {
  // Segmented depth profile: cells 20..35 and 100..110 at 3000 mm, so the bands' boundaries
  // are 19.5, 35.5 and 99.5, 110.5 (cells are unit intervals around integer positions).
  std::vector<cv::Point2d> samples;
  for (int x = 0; x < 200; ++x) {
    samples.emplace_back(x, (x >= 20 && x <= 35) || (x >= 100 && x <= 110) ? 3000.0 : 0.0);
  }
  const auto fit = FitDoubleGaussian({}, samples);
  ASSERT_TRUE(fit.success) << fit.message;
  constexpr double kTolCells = 0.05;  // discretization of the band into cells
  const RingEdges edges = RingEdgesFromFit(fit.model, kLeastSquaresBandHalfWidthSigmas);
  EXPECT_NEAR(edges.e1, 19.5, kTolCells);
  EXPECT_NEAR(edges.e2, 35.5, kTolCells);
  EXPECT_NEAR(edges.e3, 99.5, kTolCells);
  EXPECT_NEAR(edges.e4, 110.5, kTolCells);
  // The moment-matched constant overestimates each side's width by sqrt(3) / 1.4.
  const RingEdges wide = RingEdgesFromFit(fit.model);
  EXPECT_NEAR((wide.e2 - wide.e1) / 16, std::sqrt(3.0) / kLeastSquaresBandHalfWidthSigmas, 0.01);
}

}  // namespace
}  // namespace drogue
