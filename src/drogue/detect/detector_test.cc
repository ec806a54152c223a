#include "drogue/detect/detector.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "drogue/training/detector_training.h"
#include "drogue/util/error.h"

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
