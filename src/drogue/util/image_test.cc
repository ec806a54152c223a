#include "drogue/util/image.h"

#include <gtest/gtest.h>

#include "drogue/util/error.h"

namespace drogue {
namespace {

TEST(ReduceImage, AveragesWholeBlocksAndDropsThePartialOnes) {
  cv::Mat image(7, 9, CV_8UC1, cv::Scalar(0));
  image(cv::Rect(0, 0, 3, 3)).setTo(90);  // one 3x3 block
  image.at<uchar>(3, 4) = 90;             // one ninth of the block (1, 1)
  image.row(6).setTo(255);                // a partial block row: dropped
  const cv::Mat reduced = ReduceImage(image, 3);
  ASSERT_EQ(reduced.size(), cv::Size(3, 2));
  EXPECT_EQ(reduced.at<uchar>(0, 0), 90);
  EXPECT_EQ(reduced.at<uchar>(1, 1), 10);
  EXPECT_EQ(cv::countNonZero(reduced), 2);
}

TEST(ReduceImage, ReturnsTheImageForFactorOneAndRejectsBadInput) {
  const cv::Mat image(4, 4, CV_8UC1, cv::Scalar(7));
  EXPECT_EQ(ReduceImage(image, 1).data, image.data);
  EXPECT_THROW(ReduceImage(cv::Mat(), 2), InputError);
  EXPECT_THROW(ReduceImage(image, 0), InputError);
  EXPECT_THROW(ReduceImage(image, 5), InputError);
}

}  // namespace
}  // namespace drogue
