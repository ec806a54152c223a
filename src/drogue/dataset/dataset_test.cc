#include "drogue/dataset/dataset.h"

#include <filesystem>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "drogue/util/error.h"

namespace drogue {
namespace {

namespace fs = std::filesystem;

StereoRig SmallRig() {
  StereoRig rig = PaperRig();
  rig.image_size = cv::Size(64, 48);
  rig.K1(0, 2) = rig.K2(0, 2) = 31.5;
  rig.K1(1, 2) = rig.K2(1, 2) = 23.5;
  return rig;
}

fs::path FreshDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("drogue_dataset_test_" + name);
  fs::remove_all(dir);
  return dir;
}

cv::Mat Pattern(const StereoRig& rig, int seed) {
  cv::Mat image(rig.image_size, CV_8UC1);
  cv::RNG rng(seed);
  rng.fill(image, cv::RNG::UNIFORM, 0, 256);
  return image;
}

GroundTruthRow Row(double u) {
  GroundTruthRow row;
  row.center_px = {u, 20.25};
  row.center_in_left_mm = {1.5, -2.5, 2120};
  row.axis_in_left = {0, 0, 1};
  return row;
}

TEST(Dataset, RoundTripKeepsImagesCalibrationAndGroundTruth) {
  const fs::path dir = FreshDir("round_trip");
  const StereoRig rig = SmallRig();
  {
    DatasetWriter writer(dir.string(), rig);
    writer.Add(0, Pattern(rig, 1), Pattern(rig, 2), Row(10.125));
    writer.Add(1, Pattern(rig, 3), Pattern(rig, 4), std::nullopt);  // a negative
    writer.Add(2, Pattern(rig, 5), Pattern(rig, 6), Row(30.5));
    writer.Finish();
  }
  const Dataset dataset = Dataset::Open(dir.string());
  EXPECT_EQ(dataset.rig().image_size, rig.image_size);
  EXPECT_NEAR(cv::norm(dataset.rig().K1 - rig.K1), 0, 1e-9);
  ASSERT_EQ(dataset.num_frames(), 3);
  EXPECT_EQ(dataset.frame_ids(), (std::vector<int>{0, 1, 2}));
  const Dataset::Frame frame = dataset.Load(2);
  EXPECT_TRUE(frame.error.empty()) << frame.error;
  EXPECT_EQ(cv::norm(frame.left, Pattern(rig, 5), cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(frame.right, Pattern(rig, 6), cv::NORM_INF), 0);
  ASSERT_EQ(dataset.ground_truth().size(), 2u);
  ASSERT_TRUE(dataset.GroundTruthFor(2).has_value());
  EXPECT_NEAR(dataset.GroundTruthFor(2)->center_px.x, 30.5, 1e-6);
  EXPECT_EQ(dataset.GroundTruthFor(2)->frame, 2);
  EXPECT_FALSE(dataset.GroundTruthFor(1).has_value());
  EXPECT_EQ(dataset.pairing_message(), "");
}

TEST(Dataset, MissingOrWrongSizedFrameIsReportedNotThrown) {
  const fs::path dir = FreshDir("missing");
  const StereoRig rig = SmallRig();
  {
    DatasetWriter writer(dir.string(), rig);
    for (int i = 0; i < 3; ++i) writer.Add(i, Pattern(rig, i), Pattern(rig, i + 10), Row(i));
    writer.Finish();
  }
  fs::remove(FramePath(dir.string(), "right", 1));
  cv::imwrite(FramePath(dir.string(), "left", 2), cv::Mat(10, 10, CV_8UC1, cv::Scalar(0)));
  const Dataset dataset = Dataset::Open(dir.string());
  EXPECT_EQ(dataset.frame_ids(), (std::vector<int>{0, 1, 2}));
  EXPECT_NE(dataset.pairing_message().find("left/ has 3 frames, right/ 2"), std::string::npos)
      << dataset.pairing_message();
  EXPECT_NE(dataset.pairing_message().find("(1)"), std::string::npos) << dataset.pairing_message();
  EXPECT_TRUE(dataset.Load(0).error.empty());
  const Dataset::Frame missing = dataset.Load(1);
  EXPECT_NE(missing.error.find("right/000001.png: missing"), std::string::npos) << missing.error;
  EXPECT_FALSE(missing.left.empty());
  EXPECT_NE(dataset.Load(2).error.find("10x10"), std::string::npos) << dataset.Load(2).error;
  EXPECT_FALSE(dataset.Load(7).error.empty());
}

TEST(Dataset, OpenThrowsForMissingDirectoryOrCalibration) {
  const fs::path dir = FreshDir("no_calib");
  EXPECT_THROW(Dataset::Open(dir.string()), InputError);
  fs::create_directories(dir / "left");
  try {
    Dataset::Open(dir.string());
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("calib.yaml"), std::string::npos) << e.what();
  }
}

TEST(DatasetWriter, ThrowsNamingThePathWhenItCannotWrite) {
  const fs::path file = FreshDir("not_a_dir");
  { std::FILE* f = std::fopen(file.c_str(), "w"); std::fclose(f); }
  try {
    DatasetWriter writer((file / "sub").string(), SmallRig());
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
  }
  fs::remove(file);
}

TEST(DatasetWriter, ReplacesAnExistingDatasetWholeOnlyAtFinish) {
  const fs::path dir = FreshDir("replaced");
  const StereoRig rig = SmallRig();
  {
    DatasetWriter writer(dir.string(), rig);
    for (int i = 0; i < 3; ++i) writer.Add(i, Pattern(rig, i), Pattern(rig, i + 10), Row(i));
    writer.Finish();
  }
  {
    DatasetWriter unfinished(dir.string(), rig);
    unfinished.Add(0, Pattern(rig, 7), Pattern(rig, 8), std::nullopt);
  }
  EXPECT_EQ(Dataset::Open(dir.string()).num_frames(), 3);  // untouched without Finish
  {
    DatasetWriter writer(dir.string(), rig);
    writer.Add(0, Pattern(rig, 7), Pattern(rig, 8), std::nullopt);
    writer.Finish();
  }
  const Dataset dataset = Dataset::Open(dir.string());
  EXPECT_EQ(dataset.frame_ids(), (std::vector<int>{0}));  // no stale frame of the old one
  EXPECT_TRUE(dataset.ground_truth().empty());
  EXPECT_EQ(cv::norm(dataset.Load(0).left, Pattern(rig, 7), cv::NORM_INF), 0);
  for (const auto& entry : fs::directory_iterator(dir.parent_path())) {
    EXPECT_EQ(entry.path().filename().string().find(dir.filename().string() + ".tmp-"),
              std::string::npos) << entry.path();
  }
}

TEST(DatasetWriter, RejectsAnImageOfTheWrongSize) {
  const fs::path dir = FreshDir("wrong_size");
  const StereoRig rig = SmallRig();
  DatasetWriter writer(dir.string(), rig);
  EXPECT_THROW(writer.Add(0, cv::Mat(5, 5, CV_8UC1), Pattern(rig, 1), std::nullopt), InputError);
}

}  // namespace
}  // namespace drogue
