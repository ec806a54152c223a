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
//
// Axis error of an ok frame carrying axis_in_left: the angle (deg) between it and the
// ground-truth axis, atan2(|a x a_gt|, a . a_gt) (both point from the rim plane into the
// drogue). ok_without_axis counts the matched ok frames that report no axis.
//
// Temporal behaviour (what the temporal filter, --filter kalman, changes): over pairs of
// consecutive frames f-1, f that are both matched ok frames with center_mm, e = X - X_gt (mm),
//   jitter_mm = RMS |e_f - e_{f-1}| (how much the error changes from frame to frame),
//   lag_frames = mean of -(e_f . v) / |v|² over the pairs where the truth moved, v =
//   X_gt(f) - X_gt(f-1), |v| >= 1 mm (0: no lag; 1: the estimate trails by one frame),
// and, over the pairs that both carry an axis, axis_jitter_deg = RMS of the angle between
// the frame-to-frame rotations of the result's and the true axis, |(a_f - a_{f-1}) -
// (g_f - g_{f-1})| in degrees (small angles).
//
// Stage 1 (detection and tracking). A matched frame is found when its result is ok and its
// box_px contains the ground-truth center_px (closed box: x <= u <= x + w, y <= v <= y + h).
//   - wrong_box_frames: the matched ok frames that are not found (no box, or the box misses).
//   - false_ok_frames: ok results whose frame has no ground truth (a center reported while
//     the drogue's center is out of view); they are in without_ground_truth_frames too.
// A method's sequence is the union of the ground-truth frames and its result frames, sorted
// (the runner writes a line for every frame; a frame in neither file is not in it). A visible
// run is a maximal stretch of consecutive ground-truth frames of the sequence. Delays count
// frames of the sequence.
//   - An appearance is the first frame of a run. Its delay: frames from it to the run's first
//     found frame (0: found at once); none in the run: never acquired.
//   - A loss while visible is a frame of a run whose result is not ok (lost or missing) while
//     the previous frame's is ok. Its delay: frames from it to the run's next ok frame (1: one
//     frame lost); none in the run: never reacquired.
// Mean and max delay are over the events that have a delay; absent when none has.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "drogue/dataset/groundtruth.h"
#include "drogue/dataset/results.h"

namespace drogue {

// A stage-1 event (appearance or loss while visible) and its delay, as defined above.
struct Reacquisition {
  int frame = 0;
  std::optional<int> delay_frames;  // absent: not found again within the visible run
};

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
  // Axis error over the ok frames carrying an axis; absent when there are none.
  int frames_with_axis = 0;
  int ok_without_axis = 0;  // matched ok frames without an axis
  std::optional<double> rms_axis_deg, median_axis_deg, max_axis_deg;
  // Temporal figures (above); absent without the pairs they need.
  std::optional<double> jitter_mm, lag_frames, axis_jitter_deg;
  // Stage 1.
  std::vector<int> wrong_box_frames;  // matched ok frames whose box is absent or misses
  std::vector<int> false_ok_frames;   // ok results without ground truth
  std::vector<Reacquisition> appearances;           // in frame order
  std::optional<double> mean_appearance_delay_frames;
  std::optional<int> max_appearance_delay_frames;
  int never_acquired = 0;                           // appearances without a delay
  std::vector<Reacquisition> losses_while_visible;  // in frame order
  std::optional<double> mean_loss_delay_frames;
  std::optional<int> max_loss_delay_frames;
  int never_reacquired = 0;                         // losses without a delay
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

// Evaluate on files: DATASET_DIR/groundtruth.csv and a results file (malformed lines are
// reported in the EvalReport, not thrown). Throws InputError naming a file that cannot be
// read.
EvalReport EvaluateFiles(const std::string& dataset_dir, const std::string& results_path);

// A human-readable table: a line of totals (ground-truth frames, result lines, malformed
// lines), then one column per method and one row per figure ("-" where absent), in groups
// (counts; pixel errors; mm and sigma; axis; stage 1) parted by blank lines. The malformed
// lines themselves are in the JSON (and the CLI lists them on stderr).
std::string FormatTable(const EvalReport& report);

// A text table of `rows` (the first the header): the first column left-aligned, the others
// right-aligned, two spaces apart, one line a row.
std::string FormatRows(const std::vector<std::vector<std::string>>& rows);

// The same as one JSON object; absent figures are null.
nlohmann::json ToJson(const EvalReport& report);

}  // namespace drogue
