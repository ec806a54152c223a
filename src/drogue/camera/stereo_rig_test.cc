#include "drogue/camera/stereo_rig.h"

#include <gtest/gtest.h>

#include "drogue/util/error.h"

namespace drogue {
namespace {

TEST(StereoRig, PaperRigHasThePrintedBaselineAndPassesCheck) {
  const StereoRig rig = PaperRig();
  EXPECT_NO_THROW(rig.Check());
  // |T| of the paper's T = [-234.21569 0.56396 2.83945] mm.
  EXPECT_NEAR(rig.BaselineMm(), 234.2336, 1e-3);
}

TEST(StereoRig, ProjectionOfAPointOnTheLeftAxisIsThePrincipalPoint) {
  const StereoRig rig = PaperRig();
  const auto px = ProjectToLeft(rig, {cv::Point3d(0, 0, 2000)});
  ASSERT_EQ(px.size(), 1u);
  EXPECT_NEAR(px[0].x, rig.K1(0, 2), 1e-9);
  EXPECT_NEAR(px[0].y, rig.K1(1, 2), 1e-9);
}

TEST(BoundingBoxPx, SpansTheExtremesOfThePoints) {
  const cv::Rect2d box = BoundingBoxPx({{3.5, -1}, {-2, 4.25}, {0, 0}});
  EXPECT_EQ(box, cv::Rect2d(-2, -1, 5.5, 5.25));
  EXPECT_EQ(BoundingBoxPx({{7, 8}}), cv::Rect2d(7, 8, 0, 0));
  EXPECT_THROW(BoundingBoxPx({}), InputError);
}

TEST(StereoRig, CheckRejectsNonPositiveFocalLength) {
  StereoRig rig = PaperRig();
  rig.K2(1, 1) = 0;
  EXPECT_THROW(rig.Check(), InputError);
}

}  // namespace
}  // namespace drogue
