#include "drogue/camera/calibration_io.h"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

#include <gtest/gtest.h>

#include "drogue/util/error.h"

namespace drogue {
namespace {

namespace fs = std::filesystem;

// A file of this test, removed at the end of the scope.
class TempFile {
 public:
  explicit TempFile(const std::string& name)
      : path_((fs::temp_directory_path() /
               ("drogue_calibration_io_test_" + std::to_string(getpid()) + "_" + name))
                  .string()) {}
  ~TempFile() { fs::remove(path_); }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// A rig whose every field differs from the defaults and has digits in all 17 places.
StereoRig TestRig() {
  StereoRig rig = PaperRig();
  rig.D1 = {-0.0512345678901234, 0.0212345678901234, 1e-4 / 3, -2e-4 / 7, 0.001 / 9};
  rig.D2 = {-0.0498765432109876, 0.0187654321098765, -1e-4 / 7, 3e-4 / 11, -0.002 / 13};
  rig.K2(0, 1) = 0.125 / 3;  // skew
  return rig;
}

// The canonical keys of `rig`, with `replaced` substituted and `dropped` left out.
void WriteCanonicalWith(const StereoRig& rig, const std::string& path,
                        const std::map<std::string, cv::Mat>& replaced,
                        const std::string& dropped = "") {
  std::map<std::string, cv::Mat> matrices = {
      {"K1", cv::Mat(rig.K1)}, {"D1", cv::Mat(rig.D1).t()}, {"K2", cv::Mat(rig.K2)},
      {"D2", cv::Mat(rig.D2).t()}, {"R", cv::Mat(rig.R)}, {"T", cv::Mat(rig.T_mm)}};
  for (const auto& [key, m] : replaced) matrices[key] = m;
  cv::FileStorage fs(path, cv::FileStorage::WRITE);
  if (dropped != "image_width") fs << "image_width" << rig.image_size.width;
  fs << "image_height" << rig.image_size.height;
  for (const auto& [key, m] : matrices) {
    if (key != dropped) fs << key << m;
  }
}

// The InputError's message of ReadStereoRig(path) ("" if nothing was thrown).
std::string ReadError(const std::string& path) {
  try {
    ReadStereoRig(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(CalibrationIo, WriteThenReadGivesTheSameRigExactly) {
  const TempFile file("roundtrip.yaml");
  const StereoRig rig = TestRig();
  WriteStereoRig(rig, file.path());
  const StereoRig back = ReadStereoRig(file.path());
  EXPECT_EQ(back.image_size, rig.image_size);
  EXPECT_EQ(back.K1, rig.K1);
  EXPECT_EQ(back.D1, rig.D1);
  EXPECT_EQ(back.K2, rig.K2);
  EXPECT_EQ(back.D2, rig.D2);
  EXPECT_EQ(back.R, rig.R);
  EXPECT_EQ(back.T_mm, rig.T_mm);
}

TEST(CalibrationIo, DistortionIsReadAsARowOrAColumn) {
  const TempFile file("column.yaml");
  const StereoRig rig = TestRig();
  WriteCanonicalWith(rig, file.path(), {{"D1", cv::Mat(rig.D1)}});  // 5x1
  EXPECT_EQ(ReadStereoRig(file.path()).D1, rig.D1);
}

TEST(CalibrationIo, MissingOrIllFormedKeysThrowInputErrorNamingTheFileAndKey) {
  const StereoRig rig = TestRig();
  cv::Mat nan_k2 = cv::Mat(rig.K2).clone();
  nan_k2.at<double>(0, 0) = std::nan("");
  struct Case {
    std::string name;
    std::map<std::string, cv::Mat> replaced;
    std::string dropped, expected;
  };
  const std::vector<Case> cases = {
      {"no_r", {}, "R", "missing key R"},
      {"no_width", {}, "image_width", "missing key image_width"},
      {"k1_2x3", {{"K1", cv::Mat::eye(2, 3, CV_64F)}}, "", "key K1 must be 3x3, found 2x3"},
      {"t_1x2", {{"T", cv::Mat::zeros(1, 2, CV_64F)}}, "", "key T must be 3x1, found 1x2"},
      {"d2_4", {{"D2", cv::Mat::zeros(1, 4, CV_64F)}}, "", "key D2 must be 1x5, found 1x4"},
      {"k2_nan", {{"K2", nan_k2}}, "", "key K2 has a non-finite value"},
  };
  for (const Case& c : cases) {
    const TempFile file(c.name + ".yaml");
    WriteCanonicalWith(rig, file.path(), c.replaced, c.dropped);
    const std::string message = ReadError(file.path());
    EXPECT_NE(message.find(file.path() + ": " + c.expected), std::string::npos)
        << c.name << ": " << message;
  }
}

TEST(CalibrationIo, ARigThatFailsCheckIsAnInputErrorNamingTheFile) {
  const TempFile file("not_rotation.yaml");
  WriteCanonicalWith(TestRig(), file.path(), {{"R", 2 * cv::Mat::eye(3, 3, CV_64F)}});
  const std::string message = ReadError(file.path());
  EXPECT_EQ(message.rfind(file.path() + ": ", 0), 0u) << message;
}

// The canonical file of TestRig() as written, with `line` (a key: value line) replaced.
std::string CanonicalTextWith(const std::string& key, const std::string& value) {
  const TempFile file("canonical.yaml");
  WriteStereoRig(TestRig(), file.path());
  std::ifstream in(file.path());
  std::string text;
  for (std::string line; std::getline(in, line);) {
    text += (line.rfind(key + ":", 0) == 0 ? key + ": " + value : line) + "\n";
  }
  return text;
}

TEST(CalibrationIo, IntegersFileStorageWouldMisreadAreRefusedNamingTheLine) {
  struct Case {
    std::string name, key, value, expected;
  };
  const std::vector<Case> cases = {
      {"wrap", "image_width", "99999999999", "line 3: key image_width: 99999999999 is outside"},
      {"wrap_in_range", "image_width", "4294968232", "line 3: key image_width: 4294968232 is outside"},
      {"hex", "image_height", "0x4c2", "line 4: key image_height: '0x4c2' is not a decimal integer"},
      {"octal", "image_height", "012", "line 4: key image_height: '012' is not a decimal integer"},
      {"garbage", "image_width", "1226.6xyz", "not a readable OpenCV YAML/XML calibration file"},
      {"too_large", "image_width", "200000", "image_width and image_height must be in 1..100000"},
  };
  for (const Case& c : cases) {
    const TempFile file(c.name + ".yaml");
    std::ofstream(file.path()) << CanonicalTextWith(c.key, c.value);
    const std::string message = ReadError(file.path());
    EXPECT_NE(message.find(file.path() + ": "), std::string::npos) << c.name << ": " << message;
    EXPECT_NE(message.find(c.expected), std::string::npos) << c.name << ": " << message;
  }
  const TempFile fine("fine.yaml");
  std::ofstream(fine.path()) << CanonicalTextWith("image_width", "1936");
  EXPECT_EQ(ReadError(fine.path()), "");
}

// Found by fuzz/fuzz_calibration: a file whose top level is not a map made every key
// lookup throw cv::Exception (an internal error), and OpenCV's YAML parser never returned
// on a top-level collection that ends before the end of the file (timeout).
TEST(OpenFileStorage, LayoutsOpenCvCannotReadAreInputErrorsNamingTheFileAndLine) {
  struct Case {
    std::string name, text, expected;
  };
  const std::vector<Case> cases = {
      {"list", "%YAML:1.0\n---\n- 1\n- 2\n", "line 3: the file must be a map of keys"},
      {"indented_list_then_text", "%YAML:1.0\n---\n  - 1\nx  - 2\n",
       "line 3: the file must be a map of keys"},
      {"document_end_then_list", "%YAML:1.0\n---\nimage_width: 1\n...\n- x\n",
       "line 4: a document end (...) is not supported"},
      {"marker_with_content", "%YAML:1.0\n--- a: 1\nb: 2\n", "line 2: the file must be a map"},
      {"json_list", "[1, 2]\n", "line 1: the file must be a map of keys"},
      // OpenCV's parser threw std::length_error on an empty key in a matrix.
      {"empty_key", "%YAML:1.0\n---\nK1: !!opencv-matrix\n   rows: 3\n   : 3\n   cols: 3\n",
       "not a readable OpenCV YAML/XML calibration file"},
  };
  for (const Case& c : cases) {
    const TempFile file(c.name + ".yaml");
    std::ofstream(file.path()) << c.text;
    const std::string message = ReadError(file.path());
    EXPECT_NE(message.find(file.path() + ": " + c.expected), std::string::npos)
        << c.name << ": " << message;
  }
  const TempFile fine("fine_with_comments.yaml");
  std::string text = CanonicalTextWith("image_width", "1936");
  text.replace(text.find("---\n"), 4, "# a comment\n--- # the document\n");
  std::ofstream(fine.path()) << text;
  EXPECT_EQ(ReadError(fine.path()), "");
}

// Found by fuzz/fuzz_calibration: a matrix header claiming 3 x 2147483647 values made
// FileStorage allocate 48 GB before reading the 9 values (out of memory).
TEST(CalibrationIo, AMatrixHeaderThatDisagreesWithItsDataIsRefusedBeforeAnyAllocation) {
  for (const std::string cols : {"2147483647", "4", "0"}) {
    std::string text = CanonicalTextWith("image_width", "1936");
    const std::size_t k2 = text.find("K2:");
    text.replace(text.find("cols: 3", k2), 7, "cols: " + cols);
    const TempFile file("huge_matrix.yaml");
    std::ofstream(file.path()) << text;
    EXPECT_EQ(ReadError(file.path()),
              file.path() + ": key K2 is not a matrix (rows x cols must be the number of values in data)")
        << cols;
  }
}

TEST(CalibrationIo, MissingFileIsAnInputErrorNamingIt) {
  EXPECT_NE(ReadError("/nonexistent/calib.yaml").find("/nonexistent/calib.yaml"),
            std::string::npos);
  EXPECT_THROW(WriteStereoRig(TestRig(), "/nonexistent/calib.yaml"), InputError);
}

TEST(CheckImageSize, AcceptsTheRigsSizeAndNamesTheImageOtherwise) {
  const StereoRig rig = TestRig();
  EXPECT_NO_THROW(CheckImageSize(rig, rig.image_size, "left/000000.png"));
  try {
    CheckImageSize(rig, cv::Size(640, 480), "left/000000.png");
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("left/000000.png: image is 640x480"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace drogue
