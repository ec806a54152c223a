#include "drogue/eval/metrics.h"

#include <cmath>

#include <gtest/gtest.h>

#include "drogue/util/error.h"

namespace drogue {
namespace {

constexpr double kTolerance = 1e-9;

GroundTruthRow Truth(int frame, double u, double v) {
  GroundTruthRow row;
  row.frame = frame;
  row.center_px = {u, v};
  row.center_in_left_mm = {10.0 * frame, 0, 2000};
  row.axis_in_left = {0, 0, 1};
  return row;
}

// An ok result of `method` at ground truth (u, v) + error (du, dv).
FrameResult Ok(const std::string& method, const GroundTruthRow& truth, double du, double dv) {
  FrameResult r;
  r.frame = truth.frame;
  r.ok = true;
  r.center_px = truth.center_px + cv::Point2d(du, dv);
  r.method = method;
  return r;
}

FrameResult Lost(const std::string& method, int frame) {
  FrameResult r;
  r.frame = frame;
  r.method = method;
  r.message = "too few matches";
  return r;
}

// Errors (3,4), (0,0), (-1,0): radial 5, 0, 1.
//   rms u = sqrt((9+0+1)/3) = sqrt(10/3), rms v = sqrt((16+0+0)/3) = sqrt(16/3)
//   bias u = (3+0-1)/3 = 2/3, bias v = 4/3
//   radial mean = 6/3 = 2, median of {0,1,5} = 1, max 5,
//   p95: position 0.95*(3-1) = 1.9 -> 1 + 0.9*(5-1) = 4.6
// center_mm on frames 0 and 2 with errors (3,0,4) and (0,0,-2): 3D 5 and 2,
//   rms 3d = sqrt((25+4)/2) = sqrt(14.5), rms z = sqrt((16+4)/2) = sqrt(10)
// sigma_px 2 on frame 0 (r² = 25) and 1 on frame 1 (r² = 0):
//   per-axis rms error = sqrt(mean(25/2, 0/2)) = 2.5, rms sigma = sqrt((4+1)/2) = sqrt(2.5),
//   ratio = 2.5/sqrt(2.5) = sqrt(2.5)
EvalReport HandMadeReport() {
  const std::vector<GroundTruthRow> truth = {Truth(0, 100, 200), Truth(1, 110, 210),
                                             Truth(2, 120, 220)};
  std::vector<FrameResult> results = {Ok("m", truth[0], 3, 4), Ok("m", truth[1], 0, 0),
                                      Ok("m", truth[2], -1, 0)};
  results[0].center_in_left_mm = truth[0].center_in_left_mm + cv::Point3d(3, 0, 4);
  results[2].center_in_left_mm = truth[2].center_in_left_mm + cv::Point3d(0, 0, -2);
  results[0].sigma_px = 2;
  results[1].sigma_px = 1;
  ReadReport read;
  read.lines = 4;
  read.malformed = {{7, "not JSON"}};
  return Evaluate(truth, results, read);
}

TEST(Evaluate, ReproducesHandComputedFigures) {
  const EvalReport report = HandMadeReport();
  ASSERT_EQ(report.methods.size(), 1u);
  const MethodMetrics& m = report.methods[0];
  EXPECT_EQ(m.method, "m");
  EXPECT_EQ(m.frames, 3);
  EXPECT_EQ(m.ok, 3);
  EXPECT_EQ(m.lost, 0);
  EXPECT_TRUE(m.missing_frames.empty());
  EXPECT_NEAR(*m.rms_u_px, std::sqrt(10.0 / 3), kTolerance);
  EXPECT_NEAR(*m.rms_v_px, std::sqrt(16.0 / 3), kTolerance);
  EXPECT_NEAR(*m.mean_u_px, 2.0 / 3, kTolerance);
  EXPECT_NEAR(*m.mean_v_px, 4.0 / 3, kTolerance);
  EXPECT_NEAR(*m.mean_radial_px, 2, kTolerance);
  EXPECT_NEAR(*m.median_radial_px, 1, kTolerance);
  EXPECT_NEAR(*m.p95_radial_px, 4.6, kTolerance);
  EXPECT_NEAR(*m.max_radial_px, 5, kTolerance);
  EXPECT_EQ(m.frames_with_mm, 2);
  EXPECT_NEAR(*m.rms_3d_mm, std::sqrt(14.5), kTolerance);
  EXPECT_NEAR(*m.rms_z_mm, std::sqrt(10.0), kTolerance);
  EXPECT_EQ(m.frames_with_sigma, 2);
  EXPECT_NEAR(*m.sigma_ratio, std::sqrt(2.5), kTolerance);
  EXPECT_EQ(report.ground_truth_frames, 3);
  EXPECT_EQ(report.result_lines, 4);
  ASSERT_EQ(report.malformed.size(), 1u);
  EXPECT_EQ(report.malformed[0].line, 7);
}

TEST(Evaluate, CountsLostMissingUnmatchedAndDuplicateFramesPerMethod) {
  const std::vector<GroundTruthRow> truth = {Truth(0, 10, 10), Truth(1, 20, 10), Truth(2, 30, 10),
                                             Truth(3, 40, 10)};
  const std::vector<FrameResult> results = {
      Ok("a", truth[0], 1, 0),
      Ok("b", truth[0], 0, 2),
      Lost("a", 1),
      Ok("a", truth[0], 100, 100),  // duplicate of frame 0: the first one counts
      Ok("b", truth[1], 0, -2),
      Ok("b", truth[2], 0, 2),
      Ok("b", truth[3], 0, -2),
      Lost("a", 9),  // no ground truth
  };
  const EvalReport report = Evaluate(truth, results, ReadReport{});
  ASSERT_EQ(report.methods.size(), 2u);
  const MethodMetrics& a = report.methods[0];
  EXPECT_EQ(a.method, "a");
  EXPECT_EQ(a.frames, 2);
  EXPECT_EQ(a.ok, 1);
  EXPECT_EQ(a.lost, 1);
  EXPECT_EQ(a.missing_frames, (std::vector<int>{2, 3}));
  EXPECT_EQ(a.without_ground_truth_frames, (std::vector<int>{9}));
  EXPECT_EQ(a.duplicate_frames, (std::vector<int>{0}));
  EXPECT_NEAR(*a.rms_u_px, 1, kTolerance);  // the lost frame and the duplicate are not in it
  EXPECT_NEAR(*a.rms_v_px, 0, kTolerance);
  EXPECT_FALSE(a.rms_3d_mm || a.sigma_ratio);
  const MethodMetrics& b = report.methods[1];
  EXPECT_EQ(b.frames, 4);
  EXPECT_TRUE(b.missing_frames.empty() && b.duplicate_frames.empty());
  EXPECT_NEAR(*b.rms_u_px, 0, kTolerance);
  EXPECT_NEAR(*b.rms_v_px, 2, kTolerance);
  EXPECT_NEAR(*b.mean_v_px, 0, kTolerance);
}

TEST(Evaluate, AllLostOrNoResultsLeavesFiguresAbsentWithoutThrowing) {
  const std::vector<GroundTruthRow> truth = {Truth(0, 10, 10), Truth(1, 20, 10)};
  const EvalReport lost = Evaluate(truth, {Lost("m", 0), Lost("m", 1)}, ReadReport{});
  ASSERT_EQ(lost.methods.size(), 1u);
  EXPECT_EQ(lost.methods[0].lost, 2);
  EXPECT_FALSE(lost.methods[0].rms_u_px || lost.methods[0].median_radial_px);
  EXPECT_TRUE(ToJson(lost)["methods"][0]["rms_u_px"].is_null());
  EXPECT_TRUE(Evaluate(truth, {}, ReadReport{}).methods.empty());
}

TEST(Evaluate, RejectsGroundTruthWithARepeatedFrame) {
  EXPECT_THROW(Evaluate({Truth(0, 1, 1), Truth(0, 2, 2)}, {}, ReadReport{}), InputError);
}

TEST(EvalReportOutput, JsonAndTableCarryTheFiguresAndTheMalformedLines) {
  const EvalReport report = HandMadeReport();
  const nlohmann::json j = ToJson(report);
  EXPECT_NEAR(j["methods"][0]["rms_u_px"].get<double>(), std::sqrt(10.0 / 3), kTolerance);
  EXPECT_NEAR(j["methods"][0]["p95_radial_px"].get<double>(), 4.6, kTolerance);
  EXPECT_EQ(j["methods"][0]["frames"], 3);
  EXPECT_EQ(j["malformed"][0]["line"], 7);
  const std::string table = FormatTable(report);
  EXPECT_NE(table.find("rms u (px)"), std::string::npos);
  EXPECT_NE(table.find("1.8257"), std::string::npos);  // sqrt(10/3) = 1.82574...
  EXPECT_NE(table.find("1 malformed"), std::string::npos);
}

}  // namespace
}  // namespace drogue
