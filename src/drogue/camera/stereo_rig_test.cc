#include "drogue/camera/stereo_rig.h"

#include <string>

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

// The message of rig.Check() ("" if it passes).
std::string CheckError(const StereoRig& rig) {
  try {
    rig.Check();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(StereoRig, CheckAcceptsValuesAtThePhysicalLimits) {
  StereoRig rig = PaperRig();
  rig.image_size = {kMaxImageSidePx, kMaxImageSidePx};
  rig.K1(0, 0) = kMaxFocalLengthPx;
  rig.K1(0, 2) = 2.0 * kMaxImageSidePx;  // one image width right of the image
  rig.K2(1, 2) = -1.0 * kMaxImageSidePx;  // one image height above it
  rig.D1[4] = -kMaxDistortionCoefficient;
  EXPECT_EQ(CheckError(rig), "");
}

TEST(StereoRig, CheckRefusesValuesBeyondThePhysicalLimitsNamingTheField) {
  const auto with = [](auto change) {
    StereoRig rig = PaperRig();
    change(rig);
    return CheckError(rig);
  };
  EXPECT_NE(with([](StereoRig& r) { r.image_size.width = kMaxImageSidePx + 1; })
                .find("image_width and image_height must be in 1..100000"),
            std::string::npos);
  EXPECT_NE(with([](StereoRig& r) { r.K2(1, 1) = 2 * kMaxFocalLengthPx; }).find("K2 has a focal"),
            std::string::npos);
  EXPECT_NE(with([](StereoRig& r) { r.K1(0, 2) = 1e12; }).find("K1 has its principal point"),
            std::string::npos);
  EXPECT_NE(with([](StereoRig& r) { r.K1(1, 2) = -1500; }).find("K1 has its principal point"),
            std::string::npos);
  EXPECT_NE(with([](StereoRig& r) { r.D2[0] = 1e300; }).find("D2 has a coefficient above 1000"),
            std::string::npos);
}

}  // namespace
}  // namespace drogue
