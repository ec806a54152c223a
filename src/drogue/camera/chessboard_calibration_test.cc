#include "drogue/camera/chessboard_calibration.h"

#include <unistd.h>

#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "drogue/util/error.h"

namespace drogue {
namespace {

namespace fs = std::filesystem;

// OpenCV's 13 sample pairs, 640x480, 9x6 inner corners.
constexpr int kSamplePairs = 13;
// A good chessboard calibration of these pairs reprojects well below half a pixel.
constexpr double kMaxStereoRmsPx = 0.5;
// The baseline in square units: the sample rig's cameras sit a few squares apart.
constexpr double kMinBaselineSquares = 1.0;
constexpr double kMaxBaselineSquares = 10.0;

struct SamplePairs {
  std::vector<std::string> left, right;
};

// The sample pairs (package opencv-doc). The glob leaves out left.jpg / right.jpg, which are
// unrelated images.
SamplePairs FindSamplePairs() {
  const std::string dir = DROGUE_OPENCV_SAMPLES_DIR;
  return {GlobSorted(dir + "/left[0-9]*.jpg"), GlobSorted(dir + "/right[0-9]*.jpg")};
}

// Fails naming the directory unless all sample pairs are there.
testing::AssertionResult AllSamplePairs(const SamplePairs& pairs) {
  if (pairs.left.size() == kSamplePairs && pairs.right.size() == kSamplePairs) {
    return testing::AssertionSuccess();
  }
  return testing::AssertionFailure()
         << pairs.left.size() << " left and " << pairs.right.size() << " right of the "
         << kSamplePairs << " sample pairs in " << DROGUE_OPENCV_SAMPLES_DIR
         << " (package opencv-doc)";
}

ChessboardCalibrationOptions SampleOptions(double square_mm) {
  ChessboardCalibrationOptions options;
  options.board_size = cv::Size(9, 6);
  options.square_mm = square_mm;
  return options;
}

TEST(ChessboardCalibration, CalibratesOpenCvsSamplePairsBelowHalfAPixelWithBaselineInSquares) {
  const SamplePairs pairs = FindSamplePairs();
  ASSERT_TRUE(AllSamplePairs(pairs));
  int progress_calls = 0;
  const ChessboardCalibrationResult unit = CalibrateStereoChessboard(
      SampleOptions(1.0), pairs.left, pairs.right,
      [&](int index, int count, const ChessboardPair&) {
        EXPECT_EQ(index, progress_calls++);
        EXPECT_EQ(count, kSamplePairs);
      });
  ASSERT_TRUE(unit.success) << unit.message;
  EXPECT_EQ(progress_calls, kSamplePairs);
  EXPECT_EQ(unit.used_pairs + unit.skipped_pairs, kSamplePairs);
  EXPECT_GE(unit.used_pairs, 10);
  EXPECT_LT(unit.rms_stereo_px, kMaxStereoRmsPx);
  EXPECT_LT(unit.rms_left_px, kMaxStereoRmsPx);
  EXPECT_LT(unit.rms_right_px, kMaxStereoRmsPx);
  EXPECT_EQ(unit.rig.image_size, cv::Size(640, 480));
  EXPECT_GT(unit.rig.BaselineMm(), kMinBaselineSquares);
  EXPECT_LT(unit.rig.BaselineMm(), kMaxBaselineSquares);
  // The cameras sit side by side: the right one is along +x of the left one.
  EXPECT_GT(unit.rig.RightCenterInLeftMm()[0], 0.9 * unit.rig.BaselineMm());
  // The per-pair errors make up the stereo RMS: each is sqrt(mean squared error) of one
  // view, all views have the same number of corners.
  double sum_squares = 0;
  for (const ChessboardPair& pair : unit.pairs) {
    if (!pair.used) continue;
    EXPECT_GT(pair.rms_left_px, 0) << pair.left_path;
    EXPECT_GT(pair.rms_right_px, 0) << pair.right_path;
    sum_squares += pair.rms_left_px * pair.rms_left_px + pair.rms_right_px * pair.rms_right_px;
  }
  EXPECT_NEAR(std::sqrt(sum_squares / (2 * unit.used_pairs)), unit.rms_stereo_px, 1e-6);

  // With 25 mm squares everything in 3D scales by 25; the image side does not change.
  const ChessboardCalibrationResult mm = CalibrateStereoChessboard(
      SampleOptions(25.0), pairs.left, pairs.right);
  ASSERT_TRUE(mm.success) << mm.message;
  EXPECT_NEAR(mm.rig.BaselineMm(), 25.0 * unit.rig.BaselineMm(), 1e-3 * mm.rig.BaselineMm());
  EXPECT_NEAR(mm.rms_stereo_px, unit.rms_stereo_px, 1e-3);
  EXPECT_NEAR(mm.rig.K1(0, 0), unit.rig.K1(0, 0), 1e-3 * unit.rig.K1(0, 0));
}

TEST(ChessboardCalibration, TooFewPairsWithTheBoardFailCleanly) {
  const SamplePairs pairs = FindSamplePairs();
  ASSERT_TRUE(AllSamplePairs(pairs));
  // A 7x4 board is not what the images show.
  ChessboardCalibrationOptions options = SampleOptions(25.0);
  options.board_size = cv::Size(7, 4);
  const std::vector<std::string> left(pairs.left.begin(), pairs.left.begin() + 3);
  const std::vector<std::string> right(pairs.right.begin(), pairs.right.begin() + 3);
  const ChessboardCalibrationResult result = CalibrateStereoChessboard(options, left, right);
  EXPECT_FALSE(result.success);
  EXPECT_EQ(result.used_pairs, 0);
  EXPECT_EQ(result.skipped_pairs, 3);
  EXPECT_NE(result.message.find("need at least 3"), std::string::npos) << result.message;
}

TEST(ChessboardCalibration, CornerSearchesBeyondTheTimeoutSkipThePair) {
  const SamplePairs pairs = FindSamplePairs();
  ASSERT_TRUE(AllSamplePairs(pairs));
  // No corner search of a 640x480 image ends within a nanosecond.
  ChessboardCalibrationOptions options = SampleOptions(25.0);
  options.corner_timeout_s = 1e-9;
  const std::vector<std::string> left(pairs.left.begin(), pairs.left.begin() + 3);
  const std::vector<std::string> right(pairs.right.begin(), pairs.right.begin() + 3);
  const ChessboardCalibrationResult result = CalibrateStereoChessboard(options, left, right);
  EXPECT_FALSE(result.success);
  for (const ChessboardPair& pair : result.pairs) {
    EXPECT_TRUE(pair.timed_out);
    EXPECT_FALSE(pair.used);
  }
}

TEST(ChessboardCalibration, BadInputThrowsInputErrorNamingTheFile) {
  const ChessboardCalibrationOptions options;
  EXPECT_THROW(CalibrateStereoChessboard(options, {}, {}), InputError);
  EXPECT_THROW(CalibrateStereoChessboard(options, {"a.png", "b.png"}, {"c.png"}), InputError);
  try {
    CalibrateStereoChessboard(options, {"/nonexistent/left.png"}, {"/nonexistent/right.png"});
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/left.png"), std::string::npos);
  }
  const SamplePairs pairs = FindSamplePairs();
  ASSERT_TRUE(AllSamplePairs(pairs));
  // A right image of another size than the left ones.
  const std::string small = (fs::temp_directory_path() /
                             ("drogue_chessboard_small_" + std::to_string(getpid()) + ".png"))
                                .string();
  cv::Mat image = cv::imread(pairs.right[0]);
  cv::resize(image, image, cv::Size(320, 240));
  cv::imwrite(small, image);
  try {
    CalibrateStereoChessboard(options, {pairs.left[0]}, {small});
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(small + ": image is 320x240"), std::string::npos)
        << e.what();
  }
  fs::remove(small);
}

TEST(ChessboardCalibrationOptions, CheckNamesTheBadField) {
  ChessboardCalibrationOptions options;
  options.square_mm = 0;
  EXPECT_THROW(options.Check(), InputError);
  options = {};
  options.board_size = cv::Size(6, 6);
  EXPECT_THROW(options.Check(), InputError);
  options = {};
  options.corner_timeout_s = -1;
  EXPECT_THROW(options.Check(), InputError);
  options = {};
  options.calibration_flags = cv::CALIB_RATIONAL_MODEL;
  try {
    options.Check();
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("calibration_flags"), std::string::npos);
  }
}

}  // namespace
}  // namespace drogue
