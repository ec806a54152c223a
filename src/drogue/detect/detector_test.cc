#include "drogue/detect/detector.h"

#include <map>
#include <tuple>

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
  // ml.png: a robot's ring-shaped eye that one window alone scores above the threshold.
  for (const char* name : {"aero3.jpg", "pca_test1.jpg", "ml.png"}) {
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
  constexpr double kScoreTolerance = 1e-3;  // float round-off of other summation orders
  const DetectorScene scene = RenderDetectorScene({}, true, true, kHeldOutSeed, 0);
  ASSERT_TRUE(scene.box_full_px);
  const BoostedModel model = ReadBoostedModel(DefaultDetectorModelPath());
  DetectorOptions options;
  options.score_threshold = 0;  // many windows, not only the drogue's
  ASSERT_EQ(options.stride_px, 2);
  const cv::Mat gray = ReduceImage(scene.left_gray_full, options.resize_scale);

  // Every window at a 1 px step, keyed by its box; then those the scan must return: the
  // stride's windows, and (refine) every window 1 px from one of them of score >= 0.
  using Key = std::tuple<double, double, double>;
  std::map<Key, float> expected;
  for (const ScanLevel& level : MakeScanPyramid(options, gray)) {
    const std::vector<cv::Mat> channels = ReferenceChannels(level.image);
    std::map<std::pair<int, int>, float> scores;
    for (int y0 = 0; y0 + kWindowPx <= level.image.rows; ++y0) {
      for (int x0 = 0; x0 + kWindowPx <= level.image.cols; ++x0) {
        const auto feature = [&](int f) {
          const int c = f / (kCells * kCells), i = f / kCells % kCells, j = f % kCells;
          return channels[c].at<float>(y0 + i * kCellPx, x0 + j * kCellPx);
        };
        float score = 0;
        if (model.Score(feature, &score) && score >= options.score_threshold) {
          scores[{x0, y0}] = score;
        }
      }
    }
    const auto key = [&](int x0, int y0) {
      return Key{x0 * level.fx, y0 * level.fy, kObjectPx * level.fx};
    };
    for (const auto& [at, score] : scores) {
      if (at.first % 2 != 0 || at.second % 2 != 0) continue;
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const auto near = scores.find({at.first + dx, at.second + dy});
          if (near == scores.end()) continue;
          expected[key(near->first.first, near->first.second)] = near->second;
        }
      }
    }
  }
  const std::vector<Detection> fast = ScanImage(model, options, gray);
  ASSERT_GT(expected.size(), 10u);
  ASSERT_EQ(fast.size(), expected.size());
  for (const Detection& d : fast) {
    const auto it = expected.find({d.box_full_px.x, d.box_full_px.y, d.box_full_px.width});
    ASSERT_NE(it, expected.end()) << d.box_full_px;
    EXPECT_NEAR(d.score, it->second, kScoreTolerance) << d.box_full_px;
  }
  options.refine = false;  // the stride's windows alone
  const std::vector<Detection> coarse = ScanImage(model, options, gray);
  EXPECT_LT(coarse.size(), fast.size());
  for (const Detection& d : coarse) {
    EXPECT_EQ(expected.count({d.box_full_px.x, d.box_full_px.y, d.box_full_px.width}), 1u);
  }
  // The best of them is the drogue (the reduced image's box is the full one / resize_scale).
  const Detection best = SuppressNonMaxima(fast, options.nms_iou, 1)[0];
  const cv::Rect2d truth = *scene.box_full_px;
  const double s = options.resize_scale;
  EXPECT_GE(IntersectionOverUnion(best.box_full_px,
                                  {truth.x / s, truth.y / s, truth.width / s, truth.height / s}),
            0.5);
}

TEST(WithNeighbors, KeepsTheWindowsOthersOverlap) {
  // Three windows of a cluster (IoU > 0.5 with each other), one alone, one of a negative score.
  const std::vector<Detection> windows = {{{0, 0, 100, 100}, 30},
                                          {{5, 0, 100, 100}, 25},
                                          {{0, 5, 100, 100}, 10},
                                          {{400, 400, 100, 100}, 40},
                                          {{405, 400, 100, 100}, -1}};
  const std::vector<Detection> two = WithNeighbors(windows, 20, 2);
  ASSERT_EQ(two.size(), 2u);  // the cluster's windows above 20, in order
  EXPECT_EQ(two[0].score, 30);
  EXPECT_EQ(two[1].score, 25);
  EXPECT_EQ(WithNeighbors(windows, 20, 3).size(), 0u);
  EXPECT_EQ(WithNeighbors(windows, 0, 2).size(), 3u);  // the lone 40 has only a score < 0
  EXPECT_EQ(WithNeighbors(windows, 20, 0).size(), 3u);  // none asked for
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
