// End-to-end: hostile files against the built `drogue`, one test per class (issue 14, the
// file side): image headers claiming huge sizes, non-regular files (FIFO, device,
// directory), stray output on failure, more than one line on stderr. Each bad input ends in
// exit status 2 with exactly one stderr line "drogue: error: ..." naming the file or flag and
// nothing left behind; a bad frame of a sequence is one lost frame and the run goes on.
// A reader that blocked on a FIFO would hang: ctest's timeout (tests/CMakeLists.txt) fails it.
#include <sys/stat.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "drogue/camera/calibration_io.h"
#include "drogue/dataset/dataset.h"
#include "run_drogue.h"

namespace {

namespace fs = std::filesystem;

// Exit status 2 and exactly one stderr line, "drogue: error: ...", that contains `named`.
void ExpectOneErrorLine(const CommandRun& run, const std::string& named) {
  EXPECT_EQ(run.exit_code, 2) << run.err;
  ASSERT_FALSE(run.err.empty());
  EXPECT_EQ(run.err.find('\n'), run.err.size() - 1) << "more than one line:\n" << run.err;
  EXPECT_EQ(run.err.rfind("drogue: error: ", 0), 0u) << run.err;
  EXPECT_NE(run.err.find(named), std::string::npos) << "does not name " << named << ": " << run.err;
}

// The names in `dir` (not recursive).
std::set<std::string> Entries(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) names.insert(entry.path().filename());
  return names;
}

void WriteBytes(const fs::path& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

std::string BigEndian32(std::uint32_t v) {
  return {static_cast<char>(v >> 24), static_cast<char>(v >> 16), static_cast<char>(v >> 8),
          static_cast<char>(v)};
}

// The CRC-32 of a PNG chunk (ISO 3309, as in the PNG specification's sample code).
std::uint32_t PngCrc(const std::string& bytes) {
  std::uint32_t crc = 0xFFFFFFFFu;
  for (const char byte : bytes) {
    crc ^= static_cast<std::uint8_t>(byte);
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  return crc ^ 0xFFFFFFFFu;
}

// A valid 33-byte PNG start (signature and IHDR, correct CRC) claiming width x height px,
// 8-bit gray; then an empty IEND.
std::string TinyPngClaiming(std::uint32_t width, std::uint32_t height) {
  const std::string ihdr = "IHDR" + BigEndian32(width) + BigEndian32(height) +
                           std::string("\x08\x00\x00\x00\x00", 5);
  return std::string("\x89PNG\r\n\x1a\n", 8) + BigEndian32(13) + ihdr + BigEndian32(PngCrc(ihdr)) +
         BigEndian32(0) + "IEND" + BigEndian32(PngCrc("IEND"));
}

// A JPEG of SOI and a baseline SOF0 claiming width x height px (gray), then EOI.
std::string TinyJpegClaiming(std::uint16_t width, std::uint16_t height) {
  const auto be16 = [](std::uint16_t v) {
    return std::string{static_cast<char>(v >> 8), static_cast<char>(v)};
  };
  return std::string("\xFF\xD8\xFF\xC0", 4) + be16(11) + "\x08" + be16(height) + be16(width) +
         std::string("\x01\x01\x11\x00\xFF\xD9", 6);
}

class HostileFiles : public ::testing::Test {
 protected:
  // A 2-frame smoke dataset on the paper's rig scaled down to 480x360 (fast to render).
  static void SetUpTestSuite() {
    root_ = fs::temp_directory_path() / ("drogue_hostile_files_test_" + std::to_string(getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
    drogue::WriteStereoRig(drogue::SmallPaperRig(cv::Size(480, 360)),
                           (root_ / "small.yaml").string());
    const CommandRun render = RunDrogue("render --scenario smoke --calib " +
                                        (root_ / "small.yaml").string() + " --out " +
                                        dataset().string());
    ASSERT_EQ(render.exit_code, 0) << render.err;
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }
  static fs::path dataset() { return root_ / "data"; }

  // A fresh empty directory for one test.
  fs::path Scratch(const std::string& name) const {
    const fs::path dir = root_ / name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
  }

  static fs::path root_;
};
fs::path HostileFiles::root_;

TEST_F(HostileFiles, AnImageHeaderClaimingAHugeSizeIsRefusedByNameOrLostInASequence) {
  const fs::path dir = Scratch("huge");
  const std::string png = (dir / "huge.png").string();
  const std::string jpg = (dir / "huge.jpg").string();
  WriteBytes(png, TinyPngClaiming(100000, 100000));
  WriteBytes(jpg, TinyJpegClaiming(60000, 60000));
  const std::string left = drogue::FramePath(dataset().string(), "left", 0);
  const std::string right = drogue::FramePath(dataset().string(), "right", 0);
  const std::string calib = (dataset() / "calib.yaml").string();

  ExpectOneErrorLine(RunDrogue("match " + png + " " + right), png);
  ExpectOneErrorLine(RunDrogue("match " + left + " " + jpg), jpg);
  // A BMP header (14-byte file header, 40-byte info header) claiming 9000 x 9000 px: under
  // OpenCV's own limit, over ours.
  std::string bmp_bytes = "BM" + std::string(12, '\0') + std::string("\x28\0\0\0", 4) +
                          std::string("\x28\x23\0\0\x28\x23\0\0\x01\0\x18\0", 12) +
                          std::string(24, '\0');
  const std::string bmp = (dir / "huge.bmp").string();
  WriteBytes(bmp, bmp_bytes);
  ExpectOneErrorLine(RunDrogue("match " + bmp + " " + right), bmp + ": the header claims 9000x9000");
  fs::remove(bmp);
  ExpectOneErrorLine(RunDrogue("locate --calib " + calib + " --left " + png + " --right " + right +
                               " --box 100,100,50,50"),
                     png);
  ExpectOneErrorLine(RunDrogue("calib convert " + calib + " --images '" + png + "' --out " +
                               (dir / "out.yaml").string()),
                     png);
  ExpectOneErrorLine(RunDrogue("calibrate --left '" + png + "' --right '" + right +
                               "' --board 9x6 --square 25 --out " + (dir / "c.yaml").string()),
                     png);
  // As a scenario's background photograph.
  const std::string scenario = (dir / "huge_background.yaml").string();
  WriteBytes(scenario, "%YAML:1.0\nbackground: { image: " + png +
                           " }\nposes:\n  - { position_mm: [0, 0, 2000] }\n");
  ExpectOneErrorLine(
      RunDrogue("render --scenario-file " + scenario + " --out " + (dir / "r").string()), png);
  fs::remove(scenario);
  EXPECT_EQ(Entries(dir), (std::set<std::string>{"huge.png", "huge.jpg"}));

  // In a sequence: that frame is lost with the reason, the others are run.
  const fs::path copy = dir / "data";
  fs::copy(dataset(), copy, fs::copy_options::recursive);
  WriteBytes(drogue::FramePath(copy.string(), "left", 1), TinyPngClaiming(100000, 100000));
  const CommandRun track = RunDrogue("track " + copy.string());
  ASSERT_EQ(track.exit_code, 0) << track.err;
  std::stringstream lines(track.out);
  std::vector<nlohmann::json> results;
  for (std::string line; std::getline(lines, line);) results.push_back(nlohmann::json::parse(line));
  ASSERT_EQ(results.size(), 2u) << track.out;
  EXPECT_EQ(results[0]["frame"], 0);
  EXPECT_EQ(results[1]["frame"], 1);
  EXPECT_EQ(results[1]["status"], "lost");
  EXPECT_NE(results[1]["message"].get<std::string>().find("000001.png: the header claims 100000x100000"),
            std::string::npos)
      << results[1];
}

TEST_F(HostileFiles, ANonRegularFileIsRefusedAtOnceByName) {
  const fs::path dir = Scratch("fifo");
  const std::string fifo = (dir / "fifo").string();
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  const std::string calib = (dataset() / "calib.yaml").string();
  const std::string right = drogue::FramePath(dataset().string(), "right", 0);

  ExpectOneErrorLine(RunDrogue("calib show " + fifo), fifo + ": not a regular file");
  ExpectOneErrorLine(RunDrogue("eval " + dataset().string() + " --results " + fifo),
                     fifo + ": not a regular file");
  ExpectOneErrorLine(RunDrogue("eval " + dataset().string() + " --results /dev/zero"),
                     "/dev/zero: not a regular file");
  ExpectOneErrorLine(RunDrogue("render --scenario-file " + fifo + " --out " + (dir / "out").string()),
                     fifo + ": not a regular file");
  ExpectOneErrorLine(RunDrogue("match " + fifo + " " + right), fifo + ": not a regular file");
  ExpectOneErrorLine(RunDrogue("track --calib " + calib + " --left-video " + fifo +
                               " --right-video " + fifo),
                     fifo + ": not a regular file");
  EXPECT_EQ(Entries(dir), (std::set<std::string>{"fifo"}));

  // A directory named groundtruth.csv is not a bad header.
  const fs::path copy = dir / "data";
  fs::copy(dataset(), copy, fs::copy_options::recursive);
  fs::remove(copy / "groundtruth.csv");
  fs::create_directory(copy / "groundtruth.csv");
  ExpectOneErrorLine(RunDrogue("track " + copy.string()),
                     (copy / "groundtruth.csv").string() + ": not a regular file");
}

TEST_F(HostileFiles, AFailedCommandLeavesNoOutputAndARenderReplacesADatasetWhole) {
  const fs::path dir = Scratch("stray");
  const std::string out = (dir / "o.jsonl").string();
  ExpectOneErrorLine(RunDrogue("track " + dataset().string() + " --method bogus --out " + out),
                     "bogus");
  ExpectOneErrorLine(RunDrogue("experiment --suite bogus --out " + (dir / "X").string()), "bogus");
  ExpectOneErrorLine(RunDrogue("render --scenario bogus --out " + (dir / "R").string()), "bogus");
  WriteBytes(dir / "bad.yaml", "%YAML:1.0\n---\nK1: 1\n");
  ExpectOneErrorLine(RunDrogue("calib convert " + (dir / "bad.yaml").string() + " --out " +
                               (dir / "c.yaml").string()),
                     "bad.yaml");
  EXPECT_EQ(Entries(dir), (std::set<std::string>{"bad.yaml"}));

  // Rendering into an existing dataset replaces it whole: its stale frame 7 goes.
  const fs::path copy = dir / "data";
  fs::copy(dataset(), copy, fs::copy_options::recursive);
  fs::copy_file(drogue::FramePath(copy.string(), "left", 0), drogue::FramePath(copy.string(), "left", 7));
  fs::copy_file(drogue::FramePath(copy.string(), "right", 0), drogue::FramePath(copy.string(), "right", 7));
  // A failed render leaves it as it was ...
  ExpectOneErrorLine(RunDrogue("render --scenario bogus --out " + copy.string()), "bogus");
  EXPECT_EQ(drogue::Dataset::Open(copy.string()).frame_ids(), (std::vector<int>{0, 1, 7}));
  // ... a successful one replaces it.
  const CommandRun render = RunDrogue("render --scenario smoke --calib " +
                                      (root_ / "small.yaml").string() + " --out " + copy.string());
  ASSERT_EQ(render.exit_code, 0) << render.err;
  EXPECT_EQ(drogue::Dataset::Open(copy.string()).frame_ids(), (std::vector<int>{0, 1}));
  EXPECT_EQ(Entries(dir), (std::set<std::string>{"bad.yaml", "data"}));
}

// Inputs found by fuzzing (fuzz/, scripts/fuzz.sh), each once a hang or an internal error.
TEST_F(HostileFiles, FilesFoundByFuzzingAreRefusedByName) {
  const fs::path dir = Scratch("fuzzed");
  // OpenCV's YAML parser never returned on a top level that ends before the file does.
  const std::string hangs = (dir / "hangs.yaml").string();
  WriteBytes(hangs, "%YAML:1.0\n---\n  - 1\nx  - 2\n");
  ExpectOneErrorLine(RunDrogue("calib show " + hangs), hangs + ": line 3: the file must be a map");
  ExpectOneErrorLine(RunDrogue("render --scenario-file " + hangs + " --out " + (dir / "o").string()),
                     hangs + ": line 3");
  // It threw std::length_error (exit 1) on an empty key.
  const std::string empty_key = (dir / "empty_key.yaml").string();
  WriteBytes(empty_key, "%YAML:1.0\n---\nK1: !!opencv-matrix\n   rows: 3\n   : 3\n");
  ExpectOneErrorLine(RunDrogue("calib show " + empty_key), empty_key + ": not a readable");
  EXPECT_EQ(Entries(dir), (std::set<std::string>{"empty_key.yaml", "hangs.yaml"}));
}

TEST_F(HostileFiles, CommandLineAndLibraryErrorsPrintExactlyOneLine) {
  const fs::path dir = Scratch("lines");
  ExpectOneErrorLine(RunDrogue("frobnicate"), "'frobnicate': unknown subcommand");
  ExpectOneErrorLine(RunDrogue("track --bogus"), "--bogus");
  ExpectOneErrorLine(RunDrogue("match"), "IMG");  // a missing positional argument
  const CommandRun help = RunDrogue("--help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("track"), std::string::npos);
  EXPECT_EQ(RunDrogue("track --help").exit_code, 0);

  // libpng warns about the bad CRC of an ancillary chunk of a readable 4x4 PNG; the missing
  // second image is the one error.
  const std::string png = (dir / "warns.png").string();
  std::ifstream sample(drogue::FramePath(dataset().string(), "left", 0), std::ios::binary);
  std::string real((std::istreambuf_iterator<char>(sample)), std::istreambuf_iterator<char>());
  // The real frame with a tEXt chunk of wrong CRC inserted after its IHDR (8 + 25 bytes).
  WriteBytes(png, real.substr(0, 33) + BigEndian32(4) + std::string("tEXta\0bc", 8) + BigEndian32(0) + real.substr(33));
  const CommandRun warned = RunDrogue("match " + png + " " + (dir / "missing.png").string());
  ExpectOneErrorLine(warned, (dir / "missing.png").string() + ": no such image file");

  // A video that is no video: videoio's back ends must not print their own lines.
  WriteBytes(dir / "junk.avi", "not a video");
  ExpectOneErrorLine(RunDrogue("track --calib " + (dataset() / "calib.yaml").string() +
                               " --left-video " + (dir / "junk.avi").string() + " --right-video " +
                               (dir / "junk.avi").string()),
                     "junk.avi");
  // An OpenCV exception text (several lines) comes out on one line.
  WriteBytes(dir / "model.xml", "not xml");
  ExpectOneErrorLine(RunDrogue("train-detector --evaluate-only --model " + (dir / "model.xml").string()),
                     "model.xml");
  // A model whose tree holds a nested list where numbers belong (OpenCV throws on reading it).
  WriteBytes(dir / "model.yaml",
             "%YAML:1.0\nnum_features: 512\nwindow_px: 32\nobject_px: 24\ntrees:\n"
             "  - { feature: [-1], threshold: [[0., 1.]], left: [-1], right: [-1], value: [1.] }\n");
  ExpectOneErrorLine(RunDrogue("train-detector --evaluate-only --model " + (dir / "model.yaml").string()),
                     "model.yaml: malformed tree");
}

}  // namespace
