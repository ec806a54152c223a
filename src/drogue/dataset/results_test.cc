#include "drogue/dataset/results.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include <gtest/gtest.h>

#include "drogue/util/error.h"

namespace drogue {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

FrameResult FullResult() {
  FrameResult r;
  r.frame = 17;
  r.ok = true;
  r.center_px = cv::Point2d(640.123456789, 359.000001);
  r.center_in_left_mm = cv::Point3d(-12.5, 200.25, 2001.0 / 3);
  r.axis_in_left = cv::Vec3d(0.6, 0, 0.8);
  r.box_px = cv::Rect2d(500.5, 250, 280, 220.75);
  r.confidence = 0.875;
  r.sigma_px = 0.3;
  r.method = "stage3";
  r.timing_ms = {{"track", 1.5}, {"match", 7.25}, {"center", 0.125}, {"total", 9.0}};
  r.message = "fine";
  return r;
}

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("drogue_results_test_" + name)).string();
}

TEST(FrameResultJson, RoundTripsEveryFieldBitExact) {
  const FrameResult in = FullResult();
  const std::string line = ToJsonLine(in);
  EXPECT_EQ(line.find('\n'), std::string::npos);
  const FrameResult out = ParseJsonLine(line);
  EXPECT_EQ(out.frame, in.frame);
  EXPECT_TRUE(out.ok);
  EXPECT_EQ(*out.center_px, *in.center_px);
  EXPECT_EQ(*out.center_in_left_mm, *in.center_in_left_mm);
  EXPECT_EQ(*out.axis_in_left, *in.axis_in_left);
  EXPECT_EQ(*out.box_px, *in.box_px);
  EXPECT_EQ(*out.confidence, *in.confidence);
  EXPECT_EQ(*out.sigma_px, *in.sigma_px);
  EXPECT_EQ(out.method, in.method);
  EXPECT_EQ(out.timing_ms, in.timing_ms);  // order kept: "total" stays last
  EXPECT_EQ(out.message, in.message);
}

TEST(FrameResultJson, RoundTripsLostFrameWithOptionalFieldsAbsent) {
  FrameResult in;
  in.frame = 3;
  in.method = "box";
  in.timing_ms = {{"total", 0.5}};
  in.message = "too few matches";
  const std::string line = ToJsonLine(in);
  EXPECT_NE(line.find("\"status\":\"lost\""), std::string::npos);
  EXPECT_EQ(line.find("center_px"), std::string::npos);
  EXPECT_EQ(line.find("sigma_px"), std::string::npos);
  const FrameResult out = ParseJsonLine(line);
  EXPECT_FALSE(out.ok);
  EXPECT_FALSE(out.center_px || out.center_in_left_mm || out.axis_in_left || out.box_px ||
               out.sigma_px);
  EXPECT_EQ(out.message, "too few matches");
}

TEST(FrameResultJson, WriterRefusesNaNAndInconsistentStatus) {
  FrameResult r = FullResult();
  r.center_px->x = kNaN;
  EXPECT_THROW(ToJsonLine(r), InputError);
  r = FullResult();
  r.sigma_px = kNaN;
  EXPECT_THROW(ToJsonLine(r), InputError);
  r = FullResult();
  r.timing_ms.back().second = std::numeric_limits<double>::infinity();
  EXPECT_THROW(ToJsonLine(r), InputError);
  r = FullResult();
  r.center_px.reset();
  EXPECT_THROW(ToJsonLine(r), InputError);  // ok without a center
  r = FullResult();
  r.ok = false;
  EXPECT_THROW(ToJsonLine(r), InputError);  // lost with a center
  r = FullResult();
  r.axis_in_left = cv::Vec3d(1, 1, 0);
  EXPECT_THROW(ToJsonLine(r), InputError);
  r = FullResult();
  r.confidence = 1.5;
  EXPECT_THROW(ToJsonLine(r), InputError);
}

TEST(FrameResultJson, ParserRejectsMalformedLines) {
  const char* kTiming = R"("confidence":1,"method":"m","timing_ms":{"total":1})";
  const std::vector<std::string> bad = {
      "",
      "{\"frame\":",
      "[1,2]",
      std::string(R"({"status":"lost",)") + kTiming + "}",  // no frame
      std::string(R"({"frame":-1,"status":"lost",)") + kTiming + "}",
      std::string(R"({"frame":1.5,"status":"lost",)") + kTiming + "}",
      std::string(R"({"frame":1,"status":"maybe",)") + kTiming + "}",
      std::string(R"({"frame":1,"status":"ok",)") + kTiming + "}",  // no center
      std::string(R"({"frame":1,"status":"ok","center_px":[NaN,2],)") + kTiming + "}",
      std::string(R"({"frame":1,"status":"ok","center_px":[1],)") + kTiming + "}",
      std::string(R"({"frame":1,"status":"ok","center_px":[1,null],)") + kTiming + "}",
      std::string(R"({"frame":1,"status":"ok","center_px":[1e999,2],)") + kTiming + "}",
      std::string(R"({"frame":1,"status":"ok","center_px":[1e300,2],)") + kTiming + "}",
      std::string(R"({"frame":1,"status":"ok","center_px":[1,"2"],)") + kTiming + "}",
      std::string(R"({"frame":1,"status":"lost","center_px":[1,2],)") + kTiming + "}",
      R"({"frame":1,"status":"lost","confidence":"high"})",
      R"({"frame":1,"status":"lost","method":""})",
      R"({"frame":1,"status":"lost","method":3})",
      R"({"frame":1,"status":"lost","timing_ms":[1]})",
      R"({"frame":1,"status":"ok"})",  // the minimal ok line needs center_px
  };
  for (const std::string& line : bad) {
    EXPECT_THROW(ParseJsonLine(line), InputError) << line;
  }
}

TEST(ResultsFile, WriterAndReaderRoundTripAndCountMalformedLinesByNumber) {
  const std::string path = TempPath("roundtrip.jsonl");
  {
    ResultsWriter writer(path);
    writer.Write(FullResult());
    FrameResult lost;
    lost.frame = 18;
    lost.method = "stage3";
    writer.Write(lost);
    writer.Commit();
  }
  {
    std::ofstream append(path, std::ios::app);
    append << "\n{\"frame\":19,\"status\":\"ok\",\"center_px\":[NaN,1]}\nnot json\n";
  }
  ReadReport report;
  const std::vector<FrameResult> results = ReadResults(path, &report);
  ASSERT_EQ(results.size(), 2u);
  EXPECT_EQ(results[0].frame, 17);
  EXPECT_EQ(*results[0].center_px, *FullResult().center_px);
  EXPECT_EQ(results[1].frame, 18);
  EXPECT_FALSE(results[1].ok);
  EXPECT_EQ(report.lines, 4);  // the blank line 3 is not counted
  ASSERT_EQ(report.malformed.size(), 2u);
  EXPECT_EQ(report.malformed[0].line, 4);
  EXPECT_EQ(report.malformed[1].line, 5);
  EXPECT_THROW(ReadResults(path, nullptr), InputError);
  std::filesystem::remove(path);
}

TEST(FrameResultJson, MinimalLinesOfAnotherToolParseWithOptionalFieldsEmpty) {
  const FrameResult ok = ParseJsonLine(R"({"frame":4,"status":"ok","center_px":[10.5,-2]})");
  EXPECT_EQ(ok.frame, 4);
  EXPECT_TRUE(ok.ok);
  EXPECT_EQ(*ok.center_px, cv::Point2d(10.5, -2));
  EXPECT_FALSE(ok.confidence);
  EXPECT_TRUE(ok.method.empty());
  EXPECT_TRUE(ok.timing_ms.empty());
  const FrameResult lost = ParseJsonLine(R"({"frame":5,"status":"lost"})");
  EXPECT_FALSE(lost.ok);
  EXPECT_FALSE(lost.center_px);
  // Written back, the line stays minimal (no made-up confidence, method or timing).
  EXPECT_EQ(ToJsonLine(ok), R"({"frame":4,"status":"ok","center_px":[10.5,-2.0]})");
}

TEST(ResultsFile, ALineWithoutMethodIsNamedAfterTheFile) {
  const std::string path = TempPath("their_tool.v2.jsonl");
  {
    std::ofstream out(path);
    out << R"({"frame":0,"status":"ok","center_px":[1,2]})" << "\n"
        << R"({"frame":1,"status":"ok","center_px":[3,4],"method":"named"})" << "\n";
  }
  const std::vector<FrameResult> results = ReadResults(path, nullptr);
  ASSERT_EQ(results.size(), 2u);
  EXPECT_EQ(results[0].method, "drogue_results_test_their_tool.v2");
  EXPECT_EQ(results[1].method, "named");
  std::filesystem::remove(path);
}

TEST(ResultsFile, MissingOrUnwritablePathThrowsNamingIt) {
  const std::string missing = TempPath("does_not_exist.jsonl");
  try {
    ReadReport report;
    ReadResults(missing, &report);
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos);
  }
  EXPECT_THROW(ReadResults(std::filesystem::temp_directory_path().string(), nullptr), InputError);
  EXPECT_THROW(ResultsWriter("/nonexistent_dir_for_drogue/x.jsonl"), InputError);
}

TEST(ResultsFile, WriterLeavesNoFileUnlessCommitted) {
  const std::string path = TempPath("uncommitted.jsonl");
  {
    ResultsWriter writer(path);
    writer.Write(FullResult());
  }
  EXPECT_FALSE(std::filesystem::exists(path));
  {
    ResultsWriter writer(path);
    writer.Write(FullResult());
    writer.Commit();
  }
  EXPECT_EQ(ReadResults(path, nullptr).size(), 1u);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace drogue
