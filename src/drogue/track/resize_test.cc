#include "drogue/track/resize.h"

#include <gtest/gtest.h>

#include "drogue/util/image.h"
#include "drogue/util/error.h"

namespace drogue {
namespace {

TEST(ResizeScale, FollowsEquationOneAtItsBoundaries) {
  EXPECT_EQ(ResizeScale(0), 1);
  EXPECT_EQ(ResizeScale(199), 1);
  EXPECT_EQ(ResizeScale(199.9), 1);
  EXPECT_EQ(ResizeScale(200), 2);
  EXPECT_EQ(ResizeScale(399), 2);
  EXPECT_EQ(ResizeScale(400), 3);
  EXPECT_EQ(ResizeScale(599), 3);
  EXPECT_EQ(ResizeScale(600), 4);
  EXPECT_EQ(ResizeScale(1936), 4);
  EXPECT_THROW(ResizeScale(-1), InputError);
}

TEST(ToReducedPx, MapsBoxesByDivisionOntoTheReducedImage) {
  cv::Mat image(1456, 1936, CV_8UC1, cv::Scalar(0));
  image(cv::Rect(400, 200, 120, 80)).setTo(200);  // a bright block aligned to the scale
  const cv::Mat reduced = ReduceImage(image, 4);
  ASSERT_EQ(reduced.size(), cv::Size(484, 364));
  const cv::Rect2d box = ToReducedPx(cv::Rect2d(400, 200, 120, 80), 4);
  EXPECT_EQ(box, cv::Rect2d(100, 50, 30, 20));
  EXPECT_EQ(cv::mean(reduced(cv::Rect(box)))[0], 200);
  EXPECT_EQ(cv::countNonZero(reduced), 30 * 20);
  EXPECT_EQ(ToFullPx(box, 4), cv::Rect2d(400, 200, 120, 80));
}

TEST(CompensateBox, ExpandsByScaleTimesGridOnEverySide) {
  const CompensationOptions options;  // grid 5 px: range 10 px at scale 2 (paper, 3.2)
  const cv::Rect2d roi =
      CompensateBox(options, cv::Rect2d(800, 600, 280, 270), 2, cv::Size(1936, 1456));
  EXPECT_EQ(roi, cv::Rect2d(790, 590, 300, 290));
  const cv::Rect2d roi4 =
      CompensateBox(options, cv::Rect2d(800, 600, 280, 270), 4, cv::Size(1936, 1456));
  EXPECT_EQ(roi4, cv::Rect2d(780, 580, 320, 310));
}

TEST(CompensateBox, ClipsAtTheImageBorder) {
  const CompensationOptions options;
  const cv::Rect2d roi =
      CompensateBox(options, cv::Rect2d(5, 1300, 200, 150), 3, cv::Size(1936, 1456));
  EXPECT_EQ(roi, cv::Rect2d(0, 1285, 220, 171));
  EXPECT_THROW(CompensateBox(options, cv::Rect2d(5, 5, 0, 10), 3, cv::Size(1936, 1456)),
               InputError);
  CompensationOptions bad;
  bad.grid_px = -1;
  EXPECT_THROW(CompensateBox(bad, cv::Rect2d(5, 5, 10, 10), 3, cv::Size(1936, 1456)),
               InputError);
}

}  // namespace
}  // namespace drogue
