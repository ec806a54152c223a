#include "drogue/eval/metrics.h"

#include <algorithm>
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
  EXPECT_EQ(lost.methods[0].never_acquired, 1);
  EXPECT_TRUE(lost.methods[0].wrong_box_frames.empty() && lost.methods[0].false_ok_frames.empty());
  const std::string json = ToJson(lost).dump();
  EXPECT_EQ(json.find("NaN"), std::string::npos) << json;
  EXPECT_EQ(FormatTable(lost).find("nan"), std::string::npos);
  EXPECT_TRUE(Evaluate(truth, {}, ReadReport{}).methods.empty());
}

// A box of side 40 px centred `offset` px right of the ground-truth center.
cv::Rect2d BoxAround(const GroundTruthRow& truth, double offset) {
  return {truth.center_px.x + offset - 20, truth.center_px.y - 20, 40, 40};
}

// Frames 0-11, ground truth on 0-2 and 5-11 (3-4: the drogue's center out of view):
//   0 ok (axis 0 deg), 1 ok (axis 10 deg), 2 lost, 3 ok, 4 lost, 5 lost, 6 lost,
//   7 ok (center on the box's right edge), 8 ok (box misses), 9 ok, 10 lost, 11 ok (no box).
// appearances: 0 found at once (delay 0), 5 found at 7 (delay 2): mean 1, max 2;
// losses while visible: 2 (the run ends: never reacquired), 10 (ok again at 11: delay 1);
//   5-6 are lost from the run's start, not a loss;
// wrong box: 8 (misses), 11 (none); false ok: 3;
// axis over frames 0, 1: rms sqrt((0 + 100)/2) = sqrt(50), median 5, max 10;
//   ok without axis: 7, 8, 9, 11.
EvalReport SequenceWithAGap() {
  std::vector<GroundTruthRow> truth;
  for (const int frame : {0, 1, 2, 5, 6, 7, 8, 9, 10, 11}) {
    truth.push_back(Truth(frame, 100 + 10 * frame, 200));
  }
  const auto at = [&](int frame) {
    return *std::find_if(truth.begin(), truth.end(),
                         [&](const GroundTruthRow& row) { return row.frame == frame; });
  };
  const auto ok = [&](int frame, double box_offset) {
    FrameResult r = Ok("m", at(frame), 0.5, 0);
    r.box_px = BoxAround(at(frame), box_offset);
    return r;
  };
  std::vector<FrameResult> results = {ok(0, 0), ok(1, 0), Lost("m", 2)};
  results[0].axis_in_left = cv::Vec3d(0, 0, 1);
  const double ten_deg = 10 * CV_PI / 180;
  results[1].axis_in_left = cv::Vec3d(std::sin(ten_deg), 0, std::cos(ten_deg));
  FrameResult out_of_view = Ok("m", Truth(3, 130, 200), 0, 0);
  out_of_view.box_px = cv::Rect2d(110, 180, 40, 40);
  results.push_back(out_of_view);
  for (const int frame : {4, 5, 6}) results.push_back(Lost("m", frame));
  results.push_back(ok(7, -20));  // the center on the right edge: inside (closed box)
  results.push_back(ok(8, 21));   // the center 1 px left of the box
  results.push_back(ok(9, 0));
  results.push_back(Lost("m", 10));
  results.push_back(Ok("m", at(11), 0, 0));  // no box
  return Evaluate(truth, results, ReadReport{});
}

TEST(Evaluate, MeasuresStageOneAndReacquisitionOverASequenceWithAGap) {
  const EvalReport report = SequenceWithAGap();
  ASSERT_EQ(report.methods.size(), 1u);
  const MethodMetrics& m = report.methods[0];
  EXPECT_EQ(m.frames, 10);
  EXPECT_EQ(m.ok, 6);
  EXPECT_EQ(m.lost, 4);
  EXPECT_EQ(m.without_ground_truth_frames, (std::vector<int>{3, 4}));
  EXPECT_EQ(m.false_ok_frames, (std::vector<int>{3}));
  EXPECT_EQ(m.wrong_box_frames, (std::vector<int>{8, 11}));
  ASSERT_EQ(m.appearances.size(), 2u);
  EXPECT_EQ(m.appearances[0].frame, 0);
  EXPECT_EQ(m.appearances[0].delay_frames, 0);
  EXPECT_EQ(m.appearances[1].frame, 5);
  EXPECT_EQ(m.appearances[1].delay_frames, 2);
  EXPECT_NEAR(*m.mean_appearance_delay_frames, 1, kTolerance);
  EXPECT_EQ(m.max_appearance_delay_frames, 2);
  EXPECT_EQ(m.never_acquired, 0);
  ASSERT_EQ(m.losses_while_visible.size(), 2u);
  EXPECT_EQ(m.losses_while_visible[0].frame, 2);
  EXPECT_FALSE(m.losses_while_visible[0].delay_frames);
  EXPECT_EQ(m.losses_while_visible[1].frame, 10);
  EXPECT_EQ(m.losses_while_visible[1].delay_frames, 1);
  EXPECT_NEAR(*m.mean_loss_delay_frames, 1, kTolerance);
  EXPECT_EQ(m.max_loss_delay_frames, 1);
  EXPECT_EQ(m.never_reacquired, 1);
  EXPECT_EQ(m.frames_with_axis, 2);
  EXPECT_EQ(m.ok_without_axis, 4);
  EXPECT_NEAR(*m.rms_axis_deg, std::sqrt(50.0), kTolerance);
  EXPECT_NEAR(*m.median_axis_deg, 5, kTolerance);
  EXPECT_NEAR(*m.max_axis_deg, 10, kTolerance);
  EXPECT_NEAR(*m.rms_u_px, std::sqrt(0.25 * 5 / 6), kTolerance);  // unchanged by the above
}

// The truth moves 10 mm a frame in X and its axis turns by 0.01 rad a frame; the results
// repeat the previous frame's truth (frame 0: its own) and keep the first axis. So the
// estimate trails by one frame (lag 1), its error jumps from 0 to (-10, 0, 0) once (jitter
// sqrt(100 / 3) over the 3 pairs), and the axis error turns by 2 sin(0.005) rad a frame.
TEST(Evaluate, MeasuresTheLagAndJitterOfATrailingEstimate) {
  constexpr double kTurnRad = 0.01;
  std::vector<GroundTruthRow> truth;
  std::vector<FrameResult> results;
  for (int f = 0; f < 4; ++f) {
    truth.push_back(Truth(f, 100, 100));
    truth.back().axis_in_left = {std::sin(f * kTurnRad), 0, std::cos(f * kTurnRad)};
  }
  for (int f = 0; f < 4; ++f) {
    results.push_back(Ok("m", truth[f], 0, 0));
    results.back().center_in_left_mm = truth[std::max(f - 1, 0)].center_in_left_mm;
    results.back().axis_in_left = truth[0].axis_in_left;
  }
  const MethodMetrics m = Evaluate(truth, results, {}).methods.at(0);
  EXPECT_NEAR(*m.lag_frames, 1, kTolerance);
  EXPECT_NEAR(*m.jitter_mm, std::sqrt(100.0 / 3), kTolerance);
  EXPECT_NEAR(*m.axis_jitter_deg, 2 * std::sin(kTurnRad / 2) * 180 / CV_PI, kTolerance);
}

TEST(Evaluate, NeverFoundDrogueHasAnAppearanceWithoutDelayAndNoAxisFigures) {
  const std::vector<GroundTruthRow> truth = {Truth(0, 10, 10), Truth(1, 20, 10)};
  FrameResult no_box = Ok("m", truth[1], 0, 0);
  const EvalReport report = Evaluate(truth, {Lost("m", 0), no_box}, ReadReport{});
  const MethodMetrics& m = report.methods[0];
  ASSERT_EQ(m.appearances.size(), 1u);
  EXPECT_FALSE(m.appearances[0].delay_frames);  // ok at 1, but without a box: not found
  EXPECT_EQ(m.never_acquired, 1);
  EXPECT_FALSE(m.mean_appearance_delay_frames || m.max_appearance_delay_frames);
  EXPECT_TRUE(m.losses_while_visible.empty());
  EXPECT_FALSE(m.mean_loss_delay_frames || m.max_loss_delay_frames);
  EXPECT_EQ(m.wrong_box_frames, (std::vector<int>{1}));
  EXPECT_EQ(m.frames_with_axis, 0);
  EXPECT_EQ(m.ok_without_axis, 1);
  EXPECT_FALSE(m.rms_axis_deg || m.median_axis_deg || m.max_axis_deg);
  const nlohmann::json j = ToJson(report)["methods"][0];
  for (const char* key : {"rms_axis_deg", "mean_appearance_delay_frames",
                          "max_appearance_delay_frames", "mean_loss_delay_frames"}) {
    EXPECT_TRUE(j[key].is_null()) << key;
  }
  EXPECT_TRUE(j["appearance_delays"][0]["delay_frames"].is_null());
  EXPECT_EQ(j["never_acquired"], 1);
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

TEST(EvalReportOutput, JsonAndTableCarryTheStageOneAndAxisFigures) {
  const EvalReport report = SequenceWithAGap();
  const nlohmann::json j = ToJson(report)["methods"][0];
  EXPECT_EQ(j["wrong_box_frames"], nlohmann::json({8, 11}));
  EXPECT_EQ(j["false_ok_frames"], nlohmann::json({3}));
  EXPECT_EQ(j["appearances"], 2);
  EXPECT_EQ(j["appearance_delays"][1], nlohmann::json({{"frame", 5}, {"delay_frames", 2}}));
  EXPECT_EQ(j["max_appearance_delay_frames"], 2);
  EXPECT_TRUE(j["loss_delays"][0]["delay_frames"].is_null());
  EXPECT_EQ(j["never_reacquired"], 1);
  EXPECT_NEAR(j["rms_axis_deg"].get<double>(), std::sqrt(50.0), kTolerance);
  const std::string table = FormatTable(report);
  EXPECT_NE(table.find("7.0711"), std::string::npos) << table;  // sqrt(50) = 7.07106...
  EXPECT_NE(table.find("wrong box"), std::string::npos) << table;
  EXPECT_NE(table.find("\n\n"), std::string::npos) << table;  // groups parted by blank lines
}

}  // namespace
}  // namespace drogue
