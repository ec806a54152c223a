// Accuracy of results against ground truth: the protocol of the paper's section 3 (RMS of
// the horizontal and vertical pixel error of the center point, Table 1), per method.
//
// Every result is joined with the ground-truth row of its frame. Per method and in file
// order, a result is either
//   - a duplicate: its frame was already seen for this method (the first one counts),
//   - without ground truth: its frame has no ground-truth row, or
//   - matched: counted in `frames`, and either lost (counted, never in the errors) or ok.
// Ground-truth frames with no result of the method are missing. Nothing is dropped silently.
//
// Errors of an ok frame: e_u = u - u_gt, e_v = v - v_gt (px), radial r = sqrt(e_u² + e_v²);
// where center_mm is present, the 3D error |X - X_gt| (mm) and the optical-axis error
// Z - Z_gt (mm). RMS(x) = sqrt(mean(x²)).
//
// Percentiles (median, p95) are util/statistics.h's: linear interpolation between order
// statistics, as numpy's default.
//
// Confidence calibration: sigma_px predicts the 1-sigma error per image axis
// (dataset/results.h), so over the ok frames that carry sigma_px,
//   sigma_ratio = sqrt(mean((e_u² + e_v²) / 2)) / sqrt(mean(sigma_px²));
// 1 is calibrated, > 1 overconfident, < 1 underconfident.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "drogue/dataset/groundtruth.h"
#include "drogue/dataset/results.h"

namespace drogue {

struct MethodMetrics {
  std::string method;
  int frames = 0;                                // results matched to ground truth, ok + lost
  int ok = 0;                                    // matched and ok: the frames the errors are over
  int lost = 0;                                  // matched and lost
  std::vector<int> missing_frames;               // ground-truth frames without a result
  std::vector<int> without_ground_truth_frames;  // results whose frame has no ground truth
  std::vector<int> duplicate_frames;             // one entry per extra result of a frame
  // Pixel errors over the ok frames; absent when ok == 0.
  std::optional<double> mean_u_px, mean_v_px;  // signed bias
  std::optional<double> rms_u_px, rms_v_px;
  std::optional<double> mean_radial_px, median_radial_px, p95_radial_px, max_radial_px;
  // Over the ok frames carrying center_mm; absent when there are none.
  int frames_with_mm = 0;
  std::optional<double> rms_3d_mm, rms_z_mm;
  // Over the ok frames carrying sigma_px; absent when there are none or all sigmas are 0.
  int frames_with_sigma = 0;
  std::optional<double> sigma_ratio;
};

struct EvalReport {
  int ground_truth_frames = 0;
  int result_lines = 0;                  // non-blank lines of the results file
  std::vector<MalformedLine> malformed;  // from ReadReport
  std::vector<MethodMetrics> methods;    // in order of first appearance in the results
};

// Joins and measures as described above. Throws InputError if a frame appears twice in the
// ground truth.
EvalReport Evaluate(const std::vector<GroundTruthRow>& ground_truth,
                    const std::vector<FrameResult>& results, const ReadReport& read_report);

// A human-readable table: a line of totals (ground-truth frames, result lines, malformed
// lines), then one column per method and one row per figure ("-" where absent). The malformed
// lines themselves are in the JSON (and the CLI lists them on stderr).
std::string FormatTable(const EvalReport& report);

// The same as one JSON object; absent figures are null.
nlohmann::json ToJson(const EvalReport& report);

}  // namespace drogue
