#include "drogue/pipeline/temporal_filter.h"

#include <random>

#include <gtest/gtest.h>

namespace drogue {
namespace {

// A drogue moving at constant velocity, measured with 0.5 mm noise, and a filter told so
// (acceleration noise 0.2 mm/frame^2): the filtered track's error is clearly below the
// measurement noise once the velocity is learnt.
TEST(TemporalFilter, ReducesTheNoiseOfAConstantVelocityTrack) {
  TemporalFilterOptions options;
  options.measurement_sigma_mm = 0.5;
  options.acceleration_sigma_mm = 0.2;
  TemporalFilter filter(options);
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0, 0.5);
  double raw2 = 0, filtered2 = 0;
  int count = 0;
  for (int frame = 0; frame < 200; ++frame) {
    const cv::Point3d truth(-100 + 2.0 * frame, 50 - 1.0 * frame, 2000 - 3.0 * frame);
    const cv::Point3d measured = truth + cv::Point3d(noise(rng), noise(rng), noise(rng));
    const FilteredState state = filter.Update(frame, measured, {0, 0, 1});
    if (frame >= 50) {
      raw2 += std::pow(cv::norm(measured - truth), 2);
      filtered2 += std::pow(cv::norm(state.center_in_left_mm - truth), 2);
      ++count;
    }
    EXPECT_TRUE(state.accepted);
  }
  const double raw_rms = std::sqrt(raw2 / count), filtered_rms = std::sqrt(filtered2 / count);
  EXPECT_NEAR(raw_rms, 0.5 * std::sqrt(3.0), 0.15);
  EXPECT_LT(filtered_rms, 0.75 * raw_rms);  // at least 25% less noise
}

TEST(TemporalFilter, GatesAnOutlierAndKeepsTheTrack) {
  TemporalFilter filter(TemporalFilterOptions{});
  for (int frame = 0; frame < 20; ++frame) filter.Update(frame, {0, 0, 2000.0 + frame}, {0, 0, 1});
  const FilteredState outlier = filter.Update(20, {0, 0, 2300}, {0, 0, 1});
  EXPECT_FALSE(outlier.accepted);
  const FilteredState next = filter.Update(21, {0, 0, 2021}, {0, 0, 1});
  EXPECT_TRUE(next.accepted);
  EXPECT_NEAR(next.center_in_left_mm.z, 2021, 1.0);
}

TEST(TemporalFilter, RestartsAfterALongGap) {
  TemporalFilter filter(TemporalFilterOptions{});
  for (int frame = 0; frame < 10; ++frame) filter.Update(frame, {0, 0, 2000}, {0, 0, 1});
  const FilteredState after_gap = filter.Update(100, {500, 0, 3000}, {0, 0, 1});
  EXPECT_TRUE(after_gap.accepted);
  EXPECT_NEAR(after_gap.center_in_left_mm.x, 500, 1e-9);
}

}  // namespace
}  // namespace drogue
