#include "drogue/detect/boosted_model.h"

#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "drogue/detect/channel_features.h"
#include "drogue/training/detector_training.h"
#include "drogue/util/error.h"

namespace drogue {
namespace {

// A noise image with, if `ring`, a dark/bright ring of outer radius `radius_px` at the
// center: drogue-like positives against noise and stripe negatives.
cv::Mat SyntheticWindowImage(cv::RNG& rng, bool ring, double radius_px) {
  cv::Mat image(128, 128, CV_8UC1);
  rng.fill(image, cv::RNG::UNIFORM, 60, 190);
  cv::GaussianBlur(image, image, {0, 0}, 2);
  const cv::Point center(64, 64);
  if (ring) {
    cv::circle(image, center, cvRound(radius_px), 30, cv::FILLED, cv::LINE_AA);
    cv::circle(image, center, cvRound(0.75 * radius_px), 220, cv::FILLED, cv::LINE_AA);
    cv::circle(image, center, cvRound(0.3 * radius_px), 60, cv::FILLED, cv::LINE_AA);
  } else if (rng.uniform(0, 2) == 0) {
    for (int x = rng.uniform(0, 10); x < 128; x += rng.uniform(6, 20)) {
      cv::line(image, {x, 0}, {x + rng.uniform(-40, 40), 127}, rng.uniform(0, 255), 3);
    }
  }
  return image;
}

cv::Mat SyntheticSamples(std::uint64_t seed, bool ring, int count) {
  cv::RNG rng(seed);
  cv::Mat rows(count, kNumFeatures, CV_32F);
  for (int i = 0; i < count; ++i) {
    const double radius = rng.uniform(14.0, 30.0);
    const cv::Mat image = SyntheticWindowImage(rng, ring, radius);
    CropWindowFeatures(image, {64 + rng.uniform(-1.0, 1.0), 64 + rng.uniform(-1.0, 1.0)},
                       2 * radius, rng.uniform(0, 2) == 1, rows.ptr<float>(i));
  }
  return rows;
}

TEST(ChannelFeatures, CropAtLevelOneMatchesTheWholeImageChannels) {
  cv::RNG rng(5);
  const cv::Mat image = SyntheticWindowImage(rng, true, 12);
  std::vector<float> from_scan(kNumFeatures), from_crop(kNumFeatures);
  WindowFeatures(ComputeChannels(image), 48, 40, from_scan.data());
  // Window (48, 40) holds the object square of side kObjectPx centered at (64, 56).
  CropWindowFeatures(image, {64, 56}, kObjectPx, false, from_crop.data());
  for (int f = 0; f < kNumFeatures; ++f) EXPECT_NEAR(from_scan[f], from_crop[f], 1e-5) << f;
}

TEST(ChannelFeatures, OrientationBinIsAtan2sBinAlsoAtTheEdges) {
  const auto atan_bin = [](float gx, float gy) {
    float angle = std::atan2(gy, gx);
    if (angle < 0) angle += static_cast<float>(CV_PI);
    return std::min(kNumOrientations - 1, static_cast<int>(angle * (kNumOrientations / CV_PI)));
  };
  std::vector<cv::Vec2f> gradients = {{0, 0}, {-0.f, 0}, {0, -0.f}, {-0.f, -0.f}, {1, 0},
                                      {-1, 0}, {1, -0.f}, {-1, -0.f}, {0, 1}, {0, -1}};
  cv::RNG rng(3);
  for (int i = 0; i < 100000; ++i) {
    gradients.push_back({rng.uniform(-1.f, 1.f), rng.uniform(-1.f, 1.f)});
  }
  // On and a few ulps beside every edge k π/6, at several magnitudes.
  for (int k = 0; k <= 2 * kNumOrientations; ++k) {
    for (const double magnitude : {1e-6, 0.01, 1.0, 3.0}) {
      for (const double ulps : {-4, -1, 0, 1, 4}) {
        const double angle = k * CV_PI / kNumOrientations + ulps * 1e-7;
        gradients.push_back({static_cast<float>(magnitude * std::cos(angle)),
                             static_cast<float>(magnitude * std::sin(angle))});
      }
    }
  }
  for (const cv::Vec2f& g : gradients) {
    EXPECT_EQ(OrientationBin(g[0], g[1]), atan_bin(g[0], g[1])) << g;
  }
}

TEST(ChannelFeatures, ACoarserGridSamplesTheSameCells) {
  constexpr double kTolerance = 1e-6;  // float round-off of other summation orders
  cv::RNG rng(7);
  const cv::Mat image = SyntheticWindowImage(rng, true, 20);
  const Channels fine = ComputeChannels(image, 1);
  for (const int grid_px : {2, 4}) {
    const Channels coarse = ComputeChannels(image, grid_px);
    ASSERT_EQ(coarse.planes.size(), fine.planes.size());
    for (size_t c = 0; c < fine.planes.size(); ++c) {
      ASSERT_EQ(coarse.planes[c].cols, (image.cols - kCellPx) / grid_px + 1);
      for (int v = 0; v < coarse.planes[c].rows; ++v) {
        for (int u = 0; u < coarse.planes[c].cols; ++u) {
          ASSERT_NEAR(coarse.planes[c].at<float>(v, u),
                      fine.planes[c].at<float>(v * grid_px, u * grid_px), kTolerance)
              << "grid " << grid_px << " channel " << c << " at " << u << ", " << v;
        }
      }
    }
  }
  EXPECT_THROW(ComputeChannels(image, 3), InputError);
}

TEST(BoostedModel, SeparatesHeldOutRingsFromBackgroundAndIsDeterministic) {
  BoostTrainingOptions options;
  options.num_trees = 40;
  const cv::Mat positives = SyntheticSamples(1, true, 300);
  const cv::Mat negatives = SyntheticSamples(2, false, 900);
  const BoostedModel model = TrainBoostedModel(options, positives, negatives);
  ASSERT_EQ(model.trees.size(), 40u);
  ASSERT_EQ(model.rejection_thresholds.size(), 40u);

  constexpr double kMinAccuracy = 0.97;
  const std::vector<float> pos = ScoreRows(model, SyntheticSamples(3, true, 200));
  const std::vector<float> neg = ScoreRows(model, SyntheticSamples(4, false, 200));
  int correct = 0;
  for (float s : pos) correct += s > 0;
  for (float s : neg) correct += s <= 0;
  EXPECT_GE(correct, kMinAccuracy * 400);

  // The soft cascade keeps at least cascade_recall of the training positives.
  int kept = 0;
  for (int r = 0; r < positives.rows; ++r) {
    float score = 0;
    kept += model.Score([&](int f) { return positives.at<float>(r, f); }, &score);
  }
  EXPECT_GE(kept, options.cascade_recall * positives.rows - 1);

  const BoostedModel again = TrainBoostedModel(options, positives, negatives);
  EXPECT_EQ(ScoreRows(again, negatives), ScoreRows(model, negatives));
  EXPECT_EQ(again.rejection_thresholds, model.rejection_thresholds);
}

TEST(BoostedModel, SurvivesAWriteReadRoundTripAndRejectsBadFiles) {
  BoostTrainingOptions options;
  options.num_trees = 10;
  const cv::Mat positives = SyntheticSamples(1, true, 100);
  const cv::Mat negatives = SyntheticSamples(2, false, 200);
  const BoostedModel model = TrainBoostedModel(options, positives, negatives);
  const std::string path = testing::TempDir() + "/boost_model.yaml.gz";
  WriteBoostedModel(model, path);
  const BoostedModel read = ReadBoostedModel(path);
  EXPECT_EQ(ScoreRows(read, negatives), ScoreRows(model, negatives));
  EXPECT_EQ(read.rejection_thresholds, model.rejection_thresholds);
  std::remove(path.c_str());

  EXPECT_THROW(ReadBoostedModel(testing::TempDir() + "/missing.yaml"), InputError);
  // Each a model the reader must refuse with an InputError naming the file: other
  // features, a tree node that is a nested list, a value that is not finite.
  const std::string header = "%YAML:1.0\nnum_features: 512\nwindow_px: 32\nobject_px: 24\n";
  const std::string tree = "trees:\n  - { feature: [-1], threshold: [0.], left: [-1], right: [-1], ";
  for (const std::string& text :
       {std::string("%YAML:1.0\nnum_features: 3\n"),
        header + tree + "value: [[1., 2.]], rejection: 0. }\n",
        header + tree + "value: [.nan], rejection: 0. }\n",
        header + tree + "value: [1.], rejection: .inf }\n"}) {
    const std::string bad = testing::TempDir() + "/bad_model.yaml";
    std::FILE* file = std::fopen(bad.c_str(), "w");
    std::fputs(text.c_str(), file);
    std::fclose(file);
    try {
      ReadBoostedModel(bad);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
    }
    std::remove(bad.c_str());
  }
  const std::string good = testing::TempDir() + "/one_leaf_model.yaml";
  std::FILE* file = std::fopen(good.c_str(), "w");
  std::fputs((header + tree + "value: [1.5], rejection: -2. }\n").c_str(), file);
  std::fclose(file);
  const BoostedModel one_leaf = ReadBoostedModel(good);
  ASSERT_EQ(one_leaf.trees.size(), 1u);
  EXPECT_FLOAT_EQ(one_leaf.trees[0][0].value, 1.5f);
  EXPECT_FLOAT_EQ(one_leaf.rejection_thresholds[0], -2.f);
  std::remove(good.c_str());
  EXPECT_THROW(TrainBoostedModel(options, cv::Mat(), negatives), InputError);
  options.num_trees = 0;
  EXPECT_THROW(TrainBoostedModel(options, positives, negatives), InputError);
}

}  // namespace
}  // namespace drogue
