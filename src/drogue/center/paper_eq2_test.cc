#include "drogue/center/paper_eq2.h"

#include <gtest/gtest.h>

#include "drogue/util/error.h"

namespace drogue {
namespace {

constexpr double kTol = 1e-12;

TEST(PaperEq2, MatchesTheHandComputedValue) {
  // Edges 10, 20, 60, 75; box 100 px; grid 2.
  // gap = 60 - 20 - 1 = 39; right width = 75 - 60 + 1 = 16; left width = 20 - 10 + 1 = 11;
  // denominator = 10 + 15 + 2 = 27 = 11 + 16.
  // printed:  100 + (20 + 39 * 16 / 27) * 2 = 100 + (20 + 208/9) * 2 = 100 + 776/9 = 1676/9.
  // mirrored: 100 + (20 + 39 * 11 / 27) * 2 = 100 + (20 + 143/9) * 2 = 100 + 646/9 = 1546/9.
  // inner midpoint: 100 + (20 + 60) / 2 * 2 = 180.
  const RingEdges edges{10, 20, 60, 75};
  EXPECT_NEAR(PaperEq2(edges, 100, 2), 1676.0 / 9.0, kTol);
  EXPECT_NEAR(PaperEq2Mirrored(edges, 100, 2), 1546.0 / 9.0, kTol);
  EXPECT_NEAR(InnerMidpoint(edges, 100, 2), 180.0, kTol);
}

TEST(PaperEq2, SymmetricRingGivesHalfACellBeforeTheInnerMidpoint) {
  // Both sides 11 cells wide: every variant is the gap's middle, the printed ones as
  // (e2 + e3 - 1) / 2 = 39.5 cells because of the -1 in (X3 - X2 - 1).
  const RingEdges edges{10, 20, 60, 70};
  EXPECT_NEAR(PaperEq2(edges, 100, 2), 100 + 39.5 * 2, kTol);
  EXPECT_NEAR(PaperEq2Mirrored(edges, 100, 2), 100 + 39.5 * 2, kTol);
  EXPECT_NEAR(InnerMidpoint(edges, 100, 2), 100 + 40 * 2, kTol);
}

TEST(PaperEq2, ThickerLeftSideMovesPrintedCenterLeftAndMirroredRight) {
  const RingEdges symmetric{10, 20, 60, 70};
  const RingEdges thick_left{0, 20, 60, 70};
  EXPECT_LT(PaperEq2(thick_left, 0, 1), PaperEq2(symmetric, 0, 1));
  EXPECT_GT(PaperEq2Mirrored(thick_left, 0, 1), PaperEq2Mirrored(symmetric, 0, 1));
  EXPECT_NEAR(InnerMidpoint(thick_left, 0, 1), InnerMidpoint(symmetric, 0, 1), kTol);
}

TEST(PaperEq2, GridFactorScalesOnlyTheCellPart) {
  const RingEdges edges{10, 20, 60, 75};
  EXPECT_NEAR(PaperEq2(edges, 100, 4) - 100, 2 * (PaperEq2(edges, 100, 2) - 100), 1e-10);
}

TEST(PaperEq2, ThrowsOnEdgesOutOfOrder) {
  EXPECT_THROW(PaperEq2({20, 0, 60, 50}, 0, 2), InputError);
}

}  // namespace
}  // namespace drogue
