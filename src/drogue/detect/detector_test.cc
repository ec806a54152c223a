#include "drogue/detect/detector.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "drogue/detect/channel_features.h"
#include "drogue/detect/resize_area.h"
#include "drogue/training/detector_training.h"
#include "drogue/util/error.h"
#include "drogue/util/image.h"

namespace drogue {
namespace {

constexpr std::uint64_t kHeldOutSeed = 1000003;  // DetectorEvaluationOptions' default

const Detector& CommittedDetector() {
  static const std::unique_ptr<Detector> detector = CreateDetector({});
  return *detector;
}

TEST(Detector, FindsTheDrogueInHeldOutRenders) {
  constexpr double kMinIou = 0.5;
  for (int index = 0; index < 2; ++index) {
    const DetectorScene scene = RenderDetectorScene({}, true, true, kHeldOutSeed, index);
    ASSERT_TRUE(scene.box_full_px);
    const DetectionResult result = CommittedDetector().Detect(scene.left_gray_full);
    ASSERT_TRUE(result.success) << "render " << index << ": " << result.message;
    EXPECT_GE(IntersectionOverUnion(result.detections[0].box_full_px, *scene.box_full_px),
              kMinIou)
        << "render " << index;
    for (size_t k = 1; k < result.detections.size(); ++k) {
      EXPECT_LE(result.detections[k].score, result.detections[k - 1].score);  // best first
    }
  }
}

TEST(Detector, ReportsNothingOnHeldOutPhotographsWithoutADrogue) {
  constexpr int kMaxFalsePositives = 0;
  for (const char* name : {"aero3.jpg", "pca_test1.jpg"}) {
    const std::string path = std::string(DROGUE_OPENCV_SAMPLES_DIR) + "/" + name;
    const cv::Mat photo = cv::imread(path, cv::IMREAD_GRAYSCALE);
    ASSERT_FALSE(photo.empty()) << path << " missing (package opencv-doc)";
    // Enlarged by the detector's resize_scale, so that it scans the photo's own pixels.
    cv::Mat enlarged;
    cv::resize(photo, enlarged, {}, 4, 4, cv::INTER_NEAREST);
    const DetectionResult result = CommittedDetector().Detect(enlarged);
    EXPECT_LE(static_cast<int>(result.detections.size()), kMaxFalsePositives) << name;
    EXPECT_EQ(result.success, !result.detections.empty());
  }
}

TEST(Detector, IsDeterministic) {
  const DetectorScene scene = RenderDetectorScene({}, true, true, kHeldOutSeed, 2);
  const DetectionResult a = CommittedDetector().Detect(scene.left_gray_full);
  const DetectionResult b = CommittedDetector().Detect(scene.left_gray_full);
  ASSERT_EQ(a.detections.size(), b.detections.size());
  for (size_t k = 0; k < a.detections.size(); ++k) {
    EXPECT_EQ(a.detections[k].box_full_px, b.detections[k].box_full_px);
    EXPECT_EQ(a.detections[k].score, b.detections[k].score);
  }
  EXPECT_EQ(a.windows_scanned, b.windows_scanned);
}

// The channels as first defined, straightforwardly: the orientation from atan2, every
// channel a full plane, cell means by a box filter at every pixel.
std::vector<cv::Mat> ReferenceChannels(const cv::Mat& gray8) {
  cv::Mat gray, gx, gy, magnitude, local_mean;
  gray8.convertTo(gray, CV_32F, 1.0 / 255);
  cv::Sobel(gray, gx, CV_32F, 1, 0, 3, 1.0 / 8, 0, cv::BORDER_REFLECT);
  cv::Sobel(gray, gy, CV_32F, 0, 1, 3, 1.0 / 8, 0, cv::BORDER_REFLECT);
  cv::magnitude(gx, gy, magnitude);
  cv::boxFilter(magnitude, local_mean, CV_32F, {11, 11}, {-1, -1}, true, cv::BORDER_REFLECT);
  magnitude /= local_mean + 0.01f;
  std::vector<cv::Mat> channels = {gray, magnitude};
  for (int k = 0; k < kNumOrientations; ++k) channels.push_back(cv::Mat::zeros(gray.size(), CV_32F));
  for (int y = 0; y < gray.rows; ++y) {
    for (int x = 0; x < gray.cols; ++x) {
      float angle = std::atan2(gy.at<float>(y, x), gx.at<float>(y, x));
      if (angle < 0) angle += static_cast<float>(CV_PI);
      const int bin = std::min(kNumOrientations - 1,
                               static_cast<int>(angle * (kNumOrientations / CV_PI)));
      channels[2 + bin].at<float>(y, x) = magnitude.at<float>(y, x);
    }
  }
  for (cv::Mat& channel : channels) {
    cv::boxFilter(channel, channel, CV_32F, {kCellPx, kCellPx}, {0, 0}, true, cv::BORDER_REFLECT);
  }
  return channels;
}

TEST(ScanImage, FindsTheWindowsAndScoresOfAStraightforwardScan) {
  constexpr double kMinIou = 0.9;         // of a window with the reference's
  constexpr double kScoreTolerance = 1e-3;  // float round-off of other summation orders
  const DetectorScene scene = RenderDetectorScene({}, true, true, kHeldOutSeed, 0);
  ASSERT_TRUE(scene.box_full_px);
  const BoostedModel model = ReadBoostedModel(DefaultDetectorModelPath());
  DetectorOptions options;
  options.score_threshold = 0;  // many windows, not only the drogue's
  const cv::Mat gray = ReduceImage(scene.left_gray_full, options.resize_scale);

  std::vector<Detection> reference;
  for (const ScanLevel& level : MakeScanPyramid(options, gray)) {
    const std::vector<cv::Mat> channels = ReferenceChannels(level.image);
    for (int y0 = 0; y0 + kWindowPx <= level.image.rows; y0 += options.stride_px) {
      for (int x0 = 0; x0 + kWindowPx <= level.image.cols; x0 += options.stride_px) {
        const auto feature = [&](int f) {
          const int c = f / (kCells * kCells), i = f / kCells % kCells, j = f % kCells;
          return channels[c].at<float>(y0 + i * kCellPx, x0 + j * kCellPx);
        };
        float score = 0;
        if (!model.Score(feature, &score) || score < options.score_threshold) continue;
        reference.push_back(
            {{x0 * level.fx, y0 * level.fy, kObjectPx * level.fx, kObjectPx * level.fy}, score});
      }
    }
  }
  const std::vector<Detection> fast = ScanImage(model, options, gray);
  ASSERT_EQ(fast.size(), reference.size());
  ASSERT_GT(fast.size(), 10u);
  for (size_t k = 0; k < fast.size(); ++k) {  // both in scan order
    EXPECT_GE(IntersectionOverUnion(fast[k].box_full_px, reference[k].box_full_px), kMinIou);
    EXPECT_NEAR(fast[k].score, reference[k].score, kScoreTolerance) << k;
  }
  // The best of them is the drogue (the reduced image's box is the full one / resize_scale).
  const Detection best = SuppressNonMaxima(fast, options.nms_iou, 1)[0];
  const cv::Rect2d truth = *scene.box_full_px;
  const double s = options.resize_scale;
  EXPECT_GE(IntersectionOverUnion(best.box_full_px,
                                  {truth.x / s, truth.y / s, truth.width / s, truth.height / s}),
            0.5);
}

TEST(ResizeArea, IsCvResizeInterAreaBitForBit) {
  cv::Mat image(364, 484, CV_8UC1);
  cv::RNG(11).fill(image, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(image, image, {0, 0}, 1.5);
  std::vector<cv::Size> sizes = {{483, 364}, {484, 363}, {100, 364}, {1, 1}, {7, 300}};
  for (const ScanLevel& level : MakeScanPyramid({}, image)) {
    sizes.push_back(level.image.size() - cv::Size(kWindowPx - kObjectPx, kWindowPx - kObjectPx));
  }
  for (const cv::Size& size : sizes) {
    cv::Mat expected;
    cv::resize(image, expected, size, 0, 0, cv::INTER_AREA);
    EXPECT_EQ(cv::norm(ResizeArea(image, size), expected, cv::NORM_INF), 0) << size;
  }
  EXPECT_THROW(ResizeArea(image, image.size()), InputError);
  EXPECT_THROW(ResizeArea(image, {485, 100}), InputError);
}

TEST(SuppressNonMaxima, KeepsTheBestOfOverlappingBoxes) {
  const std::vector<Detection> detections = {{{0, 0, 100, 100}, 1.0},
                                             {{5, 5, 100, 100}, 3.0},
                                             {{300, 300, 100, 100}, 2.0},
                                             {{310, 300, 100, 100}, 0.5}};
  const std::vector<Detection> kept = SuppressNonMaxima(detections, 0.3, 10);
  ASSERT_EQ(kept.size(), 2u);
  EXPECT_EQ(kept[0].score, 3.0);
  EXPECT_EQ(kept[1].score, 2.0);
  EXPECT_EQ(SuppressNonMaxima(detections, 0.3, 1).size(), 1u);
  EXPECT_NEAR(IntersectionOverUnion({0, 0, 10, 10}, {5, 0, 10, 10}), 50.0 / 150, 1e-12);
}

TEST(Detector, RejectsBadInputAndOptions) {
  EXPECT_THROW(CommittedDetector().Detect(cv::Mat()), InputError);
  EXPECT_THROW(CommittedDetector().Detect(cv::Mat(100, 100, CV_8UC3)), InputError);
  DetectorOptions options;
  options.model_path = "/nonexistent/model.yaml";
  EXPECT_THROW(CreateDetector(options), InputError);
  options = {};
  options.scale_step = 1;
  EXPECT_THROW(CreateDetector(options), InputError);
}

}  // namespace
}  // namespace drogue
