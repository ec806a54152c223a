#include "drogue/util/statistics.h"

#include <gtest/gtest.h>

#include "drogue/util/error.h"

namespace drogue {
namespace {

constexpr double kTolerance = 1e-9;

TEST(Percentile, InterpolatesBetweenOrderStatisticsLikeNumpy) {
  // numpy.percentile([4, 1, 3, 2], [0, 50, 95, 100]) = [1, 2.5, 3.85, 4]
  const std::vector<double> values = {4, 1, 3, 2};
  EXPECT_NEAR(Percentile(values, 0), 1, kTolerance);
  EXPECT_NEAR(Percentile(values, 50), 2.5, kTolerance);
  EXPECT_NEAR(Percentile(values, 95), 3.85, kTolerance);
  EXPECT_NEAR(Percentile(values, 100), 4, kTolerance);
  EXPECT_NEAR(Percentile({7}, 95), 7, kTolerance);
  EXPECT_THROW(Percentile({}, 50), InputError);
}

}  // namespace
}  // namespace drogue
