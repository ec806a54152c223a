#include "drogue/dataset/groundtruth.h"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "drogue/util/error.h"

namespace drogue {
namespace {

namespace fs = std::filesystem;

// The file keeps 6 decimals of pixels and mm and 9 of the axis: read back within half a unit
// of the last one.
constexpr double kPrintedMmPx = 0.5e-6;
constexpr double kPrintedAxis = 0.5e-9;

// A file of this test, removed at the end of the scope.
class TempFile {
 public:
  explicit TempFile(const std::string& name)
      : path_((fs::temp_directory_path() /
               ("drogue_groundtruth_test_" + std::to_string(getpid()) + "_" + name))
                  .string()) {}
  ~TempFile() { fs::remove(path_); }
  const std::string& path() const { return path_; }
  const std::string& Write(const std::string& text) const {
    std::ofstream(path_) << text;
    return path_;
  }

 private:
  std::string path_;
};

// The InputError's message of ReadGroundTruth(path) ("" if nothing was thrown).
std::string ReadError(const std::string& path) {
  try {
    ReadGroundTruth(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(GroundTruth, WrittenRowsReadBackToThePrintedDigits) {
  const TempFile file("roundtrip.csv");
  const double s = std::sqrt(1.0 / 3);
  const std::vector<GroundTruthRow> rows = {
      {0, {967.5, 727.5}, {0, 0, 2000}, {0, 0, 1}},
      {7, {1.0 / 3, 2.0 / 7}, {-123.4567891, 45.6789012, 3456.7890123}, {s, -s, s}},
  };
  WriteGroundTruth(rows, file.path());
  const std::vector<GroundTruthRow> back = ReadGroundTruth(file.path());
  ASSERT_EQ(back.size(), rows.size());
  for (size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(back[i].frame, rows[i].frame);
    EXPECT_NEAR(back[i].center_px.x, rows[i].center_px.x, kPrintedMmPx) << i;
    EXPECT_NEAR(back[i].center_px.y, rows[i].center_px.y, kPrintedMmPx) << i;
    EXPECT_LE(cv::norm(back[i].center_in_left_mm - rows[i].center_in_left_mm),
              std::sqrt(3.0) * kPrintedMmPx)
        << i;
    EXPECT_LE(cv::norm(back[i].axis_in_left - rows[i].axis_in_left),
              std::sqrt(3.0) * kPrintedAxis)
        << i;
  }
  // Values with no more digits than printed come back exactly.
  EXPECT_EQ(back[0].center_px, rows[0].center_px);
  EXPECT_EQ(back[0].center_in_left_mm, rows[0].center_in_left_mm);
  EXPECT_EQ(back[0].axis_in_left, rows[0].axis_in_left);
}

TEST(GroundTruth, ReadsCrLfLinesAndSkipsBlankOnes) {
  const TempFile file("crlf.csv");
  const auto rows = ReadGroundTruth(
      file.Write("frame,u,v,X,Y,Z,ax,ay,az\r\n\r\n3,1.5,2.5,10,20,3000,0,0,1\r\n"));
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].frame, 3);
  EXPECT_EQ(rows[0].center_px, cv::Point2d(1.5, 2.5));
  EXPECT_EQ(rows[0].axis_in_left, cv::Vec3d(0, 0, 1));
}

TEST(GroundTruth, BadFilesThrowInputErrorNamingTheFileAndLine) {
  struct Case {
    std::string name, text, expected;
  };
  const std::string header = "frame,u,v,X,Y,Z,ax,ay,az\n";
  const std::vector<Case> cases = {
      {"header", "frame,u,v,X,Y,Z\n0,1,2,3,4,5\n",
       "line 1: header must be frame,u,v,X,Y,Z,ax,ay,az"},
      {"empty", "", "line 1: header must be"},
      {"fields", header + "0,1,2,3,4,5,0,0\n", "line 2: expected 9 fields, found 8"},
      {"number", header + "0,1,2,3,4,5,0,0,1\n1,1,2x,3,4,5,0,0,1\n",
       "line 3: v: '2x' is not a number"},
      {"hex", header + "0,0x4c2,2,3,4,5,0,0,1\n", "line 2: u: '0x4c2' is not a number"},
      {"finite", header + "0,1,nan,3,4,5,0,0,1\n", "line 2: v: 'nan' is not a finite number"},
      {"overflow", header + "0,1,1e999,3,4,5,0,0,1\n", "line 2: v: '1e999' is not a finite"},
      {"huge", header + "0,1e300,2,3,4,5,0,0,1\n", "line 2: u: 1e300 is outside [-1000000000,"},
      {"frame", header + "1.5,1,2,3,4,5,0,0,1\n", "line 2: frame: '1.5' is not an integer"},
      {"negative", header + "-1,1,2,3,4,5,0,0,1\n", "line 2: frame: -1 is outside"},
      {"wrap", header + "4294967296,1,2,3,4,5,0,0,1\n", "line 2: frame: 4294967296 is outside"},
      {"zero axis", header + "0,1,2,3,4,5,0,0,0\n", "line 2: axis (ax,ay,az) must be a unit"},
      {"long axis", header + "0,1,2,3,4,5,0,0,2\n", "line 2: axis (ax,ay,az) must be a unit"},
  };
  for (const Case& c : cases) {
    const TempFile file(c.name + ".csv");
    const std::string message = ReadError(file.Write(c.text));
    EXPECT_NE(message.find(file.path() + ": " + c.expected), std::string::npos)
        << c.name << ": " << message;
  }
  EXPECT_NE(ReadError("/nonexistent/groundtruth.csv").find("/nonexistent/groundtruth.csv"),
            std::string::npos);
  EXPECT_THROW(WriteGroundTruth({}, "/nonexistent/groundtruth.csv"), InputError);
}

}  // namespace
}  // namespace drogue
