#include "drogue/sim/probe.h"

#include <gtest/gtest.h>

#include "drogue/util/error.h"

namespace drogue {
namespace {

// Closed-form intersections in double precision: exact to rounding, mm.
constexpr double kExactMm = 1e-9;

// A probe along +z from (0, 0, 1000) to its tip apex at (0, 0, 1500), radius 25 mm.
ProbeOptions AxialProbe() {
  ProbeOptions probe;
  probe.enabled = true;
  probe.base_in_left_mm = {0, 0, 1000};
  probe.tip_in_left_mm = {0, 0, 1500};
  probe.radius_mm = 25;
  return probe;
}

TEST(IntersectProbe, RayStraightAtTheAxisHitsTheCylinderAtItsDistanceLessTheRadius) {
  const ProbeOptions probe = AxialProbe();
  const ProbeHit hit = IntersectProbe(probe, {200, 0, 1200}, {-1, 0, 0});
  ASSERT_TRUE(hit.hit);
  EXPECT_NEAR(hit.distance_mm, 200 - 25, kExactMm);
  EXPECT_NEAR(cv::norm(hit.normal_in_left - cv::Vec3d(1, 0, 0)), 0, kExactMm);
  // An oblique ray from the camera's side towards the axis point (0, 0, 1200).
  const cv::Vec3d origin(300, -400, 0), target(0, 0, 1200);
  const cv::Vec3d direction = cv::normalize(target - origin);
  const ProbeHit oblique = IntersectProbe(probe, origin, direction);
  ASSERT_TRUE(oblique.hit);
  const cv::Vec3d point = origin + oblique.distance_mm * direction;
  EXPECT_NEAR(std::hypot(point[0], point[1]), 25, 1e-9);
}

TEST(IntersectProbe, RaysJustOutsideTheRadiusOrPastTheTipMiss) {
  const ProbeOptions probe = AxialProbe();
  EXPECT_FALSE(IntersectProbe(probe, {200, 25.01, 1200}, {-1, 0, 0}).hit);
  EXPECT_TRUE(IntersectProbe(probe, {200, 24.99, 1200}, {-1, 0, 0}).hit);
  EXPECT_FALSE(IntersectProbe(probe, {200, 0, 1500.01}, {-1, 0, 0}).hit);
  EXPECT_FALSE(IntersectProbe(probe, {200, 0, 999.99}, {-1, 0, 0}).hit);
  // Pointing away from the probe.
  EXPECT_FALSE(IntersectProbe(probe, {200, 0, 1200}, {1, 0, 0}).hit);
}

TEST(IntersectProbe, RayAlongTheAxisHitsTheTipApexAndTheBaseDisc) {
  const ProbeOptions probe = AxialProbe();
  const ProbeHit tip = IntersectProbe(probe, {0, 0, 1600}, {0, 0, -1});
  ASSERT_TRUE(tip.hit);
  EXPECT_NEAR(tip.distance_mm, 100, kExactMm);
  EXPECT_NEAR(cv::norm(tip.normal_in_left - cv::Vec3d(0, 0, 1)), 0, kExactMm);
  const ProbeHit base = IntersectProbe(probe, {10, 0, 0}, {0, 0, 1});
  ASSERT_TRUE(base.hit);
  EXPECT_NEAR(base.distance_mm, 1000, kExactMm);
  EXPECT_NEAR(cv::norm(base.normal_in_left - cv::Vec3d(0, 0, -1)), 0, kExactMm);
  // Off the axis by 20 mm the tip is hit on the hemisphere, sqrt(25^2 - 20^2) = 15 mm
  // in front of its center at z = 1475.
  const ProbeHit side = IntersectProbe(probe, {20, 0, 1600}, {0, 0, -1});
  ASSERT_TRUE(side.hit);
  EXPECT_NEAR(side.distance_mm, 1600 - (1475 + 15), kExactMm);
}

TEST(ProbeOptions, CheckRejectsBadValuesOnlyWhenEnabled) {
  ProbeOptions probe = AxialProbe();
  EXPECT_NO_THROW(probe.Check());
  probe.radius_mm = 0;
  EXPECT_THROW(probe.Check(), InputError);
  probe.enabled = false;
  EXPECT_NO_THROW(probe.Check());
  probe = AxialProbe();
  probe.tip_in_left_mm = {0, 0, 1020};
  EXPECT_THROW(probe.Check(), InputError);
  probe = AxialProbe();
  probe.albedo = 1.5;
  EXPECT_THROW(probe.Check(), InputError);
}

}  // namespace
}  // namespace drogue
