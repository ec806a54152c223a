#include "drogue/depth/segmentation.h"

#include <gtest/gtest.h>

#include "drogue/depth/depth_map.h"
#include "drogue/util/error.h"

namespace drogue {
namespace {

constexpr int kRoiSize = 120;

// Whether ROI pixel (x, y) is on the ring: between 28 and 58 px from the ROI's middle, where
// a box around a drogue has its ring (the center holds the coupling, the corners the sky).
bool OnRing(int x, int y) {
  const double r = std::hypot(x - (kRoiSize - 1) / 2.0, y - (kRoiSize - 1) / 2.0);
  return r >= 28 && r <= 58;
}

// The ring at gray `ring`, everything else at `rest`.
cv::Mat RingImage(uchar ring, uchar rest) {
  cv::Mat image(kRoiSize, kRoiSize, CV_8UC1);
  for (int y = 0; y < kRoiSize; ++y) {
    for (int x = 0; x < kRoiSize; ++x) image.at<uchar>(y, x) = OnRing(x, y) ? ring : rest;
  }
  return image;
}

// Without blur and dilation the mask is exactly the ring's pixels.
SegmentationOptions Sharp(SegmentationOptions::Threshold threshold) {
  SegmentationOptions options;
  options.threshold = threshold;
  options.blur_sigma_px = 0;
  options.dilate_px = 0;
  return options;
}

void ExpectMaskIsTheRing(const SegmentationResult& result) {
  ASSERT_TRUE(result.success) << result.message;
  int wrong = 0;
  for (int y = 0; y < kRoiSize; ++y) {
    for (int x = 0; x < kRoiSize; ++x) wrong += (result.mask.at<uchar>(y, x) == 255) != OnRing(x, y);
  }
  EXPECT_EQ(wrong, 0);
}

TEST(Segmentation, KeepsExactlyABrightRingByOtsuAndByAGivenThreshold) {
  const cv::Mat roi = RingImage(200, 50);
  const SegmentationResult otsu = SegmentRingCone(Sharp(SegmentationOptions::Threshold::kOtsu), roi);
  ExpectMaskIsTheRing(otsu);
  EXPECT_TRUE(otsu.ring_is_bright);
  SegmentationOptions given = Sharp(SegmentationOptions::Threshold::kGiven);
  given.given_threshold = 120;
  ExpectMaskIsTheRing(SegmentRingCone(given, roi));
}

TEST(Segmentation, KeepsADarkRingOnABrightSurround) {
  const SegmentationResult result =
      SegmentRingCone(Sharp(SegmentationOptions::Threshold::kOtsu), RingImage(40, 180));
  ExpectMaskIsTheRing(result);
  EXPECT_FALSE(result.ring_is_bright);
}

TEST(Segmentation, GivesDepthOnlyToTheRingPixels) {
  // A match at every ROI pixel, all at 2000 mm; at one pixel per cell the depth map is the
  // mask times the depth.
  const Rectification rect = ComputeRectification(PaperRig());
  const cv::Rect roi_rect(900, 700, kRoiSize, kRoiSize);
  std::vector<RectifiedMatch> matches;
  for (int y = 0; y < kRoiSize; ++y) {
    for (int x = 0; x < kRoiSize; ++x) {
      const cv::Point2d left(roi_rect.x + x, roi_rect.y + y);
      matches.push_back({left, {left.x - rect.DisparityAtDepth(2000), left.y}});
    }
  }
  const SegmentationResult segmentation =
      SegmentRingCone(Sharp(SegmentationOptions::Threshold::kOtsu), RingImage(200, 50));
  ASSERT_TRUE(segmentation.success) << segmentation.message;
  DepthMapOptions options;
  options.grid_factor = 1;
  const DepthMapResult depth = BuildDepthMap(options, rect, roi_rect, segmentation.mask, matches);
  ASSERT_TRUE(depth.success) << depth.message;
  ASSERT_EQ(depth.depth_mm.size(), cv::Size(kRoiSize, kRoiSize));
  int wrong = 0;
  for (int y = 0; y < kRoiSize; ++y) {
    for (int x = 0; x < kRoiSize; ++x) wrong += (depth.depth_mm.at<double>(y, x) > 0) != OnRing(x, y);
  }
  EXPECT_EQ(wrong, 0);
  EXPECT_EQ(depth.num_outside_mask + static_cast<int>(depth.points.size()),
            kRoiSize * kRoiSize);
}

TEST(Segmentation, SetThresholdTakesOtsuNoneOrAGrayLevelAndRefusesAnythingElse) {
  using T = SegmentationOptions::Threshold;
  SegmentationOptions options;
  options.SetThreshold("none", "t");
  EXPECT_EQ(options.threshold, T::kNone);
  options.SetThreshold("40.5", "t");
  EXPECT_EQ(options.threshold, T::kGiven);
  EXPECT_EQ(options.given_threshold, 40.5);
  options.SetThreshold("otsu", "t");
  EXPECT_EQ(options.threshold, T::kOtsu);
  for (const std::string bad : {"", "256", "0x20", "40px", "Otsu"}) {
    try {
      options.SetThreshold(bad, "--threshold");
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()),
                "--threshold '" + bad + "': expected otsu, none or a gray level 0..255");
    }
  }
  EXPECT_EQ(options.threshold, T::kOtsu);  // a refused value changes nothing
}

}  // namespace
}  // namespace drogue
