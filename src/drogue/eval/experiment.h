// The paper's accuracy experiment (section 3.3, Table 1) on the simulator.
//
// A named scenario (`paper`: 10 groups of robot-arm sweeps, 10 frames each; `hard`: random
// attitude, distance, noise and light) is rendered once into OUT/data (a dataset directory,
// dataset/dataset.h); every method then runs on those very frames through the sequence
// runner (pipeline/sequence.h), all results going to OUT/results.jsonl, and is measured
// against the ground truth with eval/metrics.h.
//
// Frames are sampled per group: a group is a run of kExperimentGroupSize consecutive
// scenario frames (the paper scenario's groups), and `frames_per_group` frames are taken
// evenly spaced from each (the paper samples "about 10" frames per group of 60-150). Frame
// ids in the dataset are the scenario's frame indices.
//
// Lateral displacement of a frame: the ground-truth center's offset from the rig axis (the
// line through the midpoint of the camera centers, parallel to the left optical axis),
// d = max(|X - X_axis|, |Y - Y_axis|) in mm: the sweep offset of the paper's horizontal and
// vertical groups. The radial pixel error r = |center_px - center_px_gt| of the ok frames is
// summarized per bin of d (kDisplacementBinMm wide), to see whether the paper's claim ("the
// larger the displacement, the greater the accuracy improvement") holds.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "drogue/center/estimator.h"
#include "drogue/eval/budget.h"
#include "drogue/eval/metrics.h"
#include "drogue/dataset/dataset.h"
#include "drogue/pipeline/sequence.h"
#include "drogue/sim/scenario.h"

namespace drogue {

inline constexpr int kExperimentGroupSize = 10;       // scenario frames per group
inline constexpr double kDisplacementBinMm = 100;     // width of a displacement bin, mm
inline constexpr double kPaperRmsVerticalPx = 0.47;   // the paper's Table 1, px
inline constexpr double kPaperRmsHorizontalPx = 0.78;

// The suite of the breakdown curves (eval/robustness.h), not a named scenario.
inline constexpr char kRobustnessSuite[] = "robustness";

struct ExperimentOptions {
  // A named scenario (sim/scenario_library.h): paper, hard, smoke, ...; or kRobustnessSuite
  // (RunRobustness, eval/robustness.h).
  std::string suite = "paper";
  // Center methods (center/estimator.h), every one by default; the first is the reference
  // of the improvement ratios.
  std::vector<std::string> methods = CenterMethodNames();
  int frames_per_group = 10;    // frames sampled from each group (robustness: from each
                                // level), 1..kExperimentGroupSize
  // Suite robustness: the sweep factors (sim/scenario_library.h, SweepFactors()); empty = all.
  std::vector<std::string> factors;
  std::uint64_t seed = 1;       // of the scenario (noise, random poses)
  std::string out_dir;          // OUT: data/, results.jsonl, experiment.json, plots
  // Stage 1 replaced by the ground-truth box (GroundTruthBoxSource, eval/groundtruth_box.h);
  // off by default: the full pipeline, detection and tracking included.
  bool box_from_groundtruth = false;
  bool plots = true;            // write the figures (eval/experiment_figures.h)

  void Check() const;
};

// Radial error of one method's ok frames with displacement in [low_mm, high_mm).
struct DisplacementBin {
  double low_mm = 0, high_mm = 0;
  int frames = 0;                  // ok frames in the bin
  std::optional<double> rms_radial_px;  // absent when frames == 0
};

struct MethodDisplacement {
  std::string method;
  std::vector<DisplacementBin> bins;  // the same bins for every method, low to high
};

// Stage-1 figures of one method's run that the results file does not hold.
struct MethodStageOne {
  std::string method;
  int detector_runs = 0;        // frames where the detector ran (SequenceSummary)
  int roi_covered = 0;          // frames whose compensated box contains the whole outline
  int roi_frames = 0;           // frames with a box and the drogue wholly inside both images
};

// Wall-clock times of one method's run.
struct MethodTiming {
  std::string method;
  double run_s = 0;                                        // the whole run, seconds
  std::vector<std::pair<std::string, StageTiming>> stages;  // per stage (SequenceSummary)
};

struct ExperimentResult {
  bool success = false;
  std::string message;
  int frames = 0;                         // frames rendered (and run per method)
  std::vector<int> frame_ids;             // their scenario frame indices (= dataset frame ids)
  EvalReport report;                      // Evaluate() on OUT/results.jsonl
  std::vector<MethodDisplacement> displacement;  // per method, in options.methods order
  std::vector<MethodStageOne> stage_one;         // per method, in options.methods order
  std::vector<MethodTiming> timing;              // per method, in options.methods order
  std::vector<StageBudget> budget;               // the paper methods' stage budget (eval/budget.h)
  std::vector<std::string> plots;         // paths of the figures written
  std::vector<std::string> notes;         // what was skipped and why (gnuplot missing, ...)
  double render_s = 0, run_s = 0, total_s = 0;  // wall-clock, seconds
};

// Reports progress: `stage` is "render" or "run <method>", `done` of `total` frames.
using ExperimentProgress = std::function<void(const std::string& stage, int done, int total)>;

// Runs the experiment described above. Throws InputError for bad options or an unwritable
// OUT; a method that loses frames is not an error (they are counted as lost).
ExperimentResult RunExperiment(const ExperimentOptions& options,
                               const ExperimentProgress& progress = {});

// Building blocks of RunExperiment (also of the sweep, eval/robustness.h):
// The scenario indices sampled: `per_group` evenly spaced frames of each run of
// kExperimentGroupSize (the middle one when per_group is 1).
std::vector<int> SampleExperimentFrames(int num_frames, int per_group);
// A frame of an experiment's dataset: frame `index` of `scenario`, written as frame `id`.
struct DatasetFrame {
  const Scenario* scenario = nullptr;
  int index = 0;
  int id = 0;
};
// Renders the frames into the dataset directory `dir` on `rig` (the scenarios' rig), as many
// at a time as there are cores; progress under `stage`.
void RenderExperimentDataset(const StereoRig& rig, const std::vector<DatasetFrame>& frames,
                             const std::string& dir, const std::string& stage,
                             const ExperimentProgress& progress);
// Runs every method of options.methods on the dataset through the sequence runner (stage 1,
// or the ground-truth box with options.box_from_groundtruth), all results into
// `results_path`; progress under `stage` + the method's name. Returns each run's summary
// and adds its times to `timing`, in options.methods order.
std::vector<SequenceSummary> RunExperimentMethods(const ExperimentOptions& options,
                                                  const Dataset& dataset,
                                                  const std::string& results_path,
                                                  const std::string& stage,
                                                  const ExperimentProgress& progress,
                                                  std::vector<MethodTiming>& timing);

// Writes `j` to `path` (OUT/experiment.json); throws InputError naming it if it cannot.
void WriteExperimentJson(const std::string& path, const nlohmann::json& j);

// What OUT/experiment.json holds: the options (suite, seed, frames_per_group,
// box_from_groundtruth), frames and frame_ids, paper_reference (Table 1's RMS), the totals of
// ToJson(result.report), and per method (options.methods order) its ToJson(EvalReport) entry
// (only "method" for a method without results) with displacement_bins, run_s,
// detector_runs, roi_covers_drogue {covered, frames} and timing_ms {stage: {median, p95}};
// then timing_s {render, run, total}, plots and notes.
nlohmann::json ToJson(const ExperimentOptions& options, const ExperimentResult& result);

// d of the header: max(|X - X_axis|, |Y - Y_axis|) of the ground-truth center, mm.
double LateralDisplacementMm(const GroundTruthRow& row, const cv::Point2d& rig_axis_mm);

// The radial error per displacement bin (see above) of each method's first result per
// frame; frames without ground truth are left out. `rig_axis_mm` is (X, Y) of the rig axis.
std::vector<MethodDisplacement> ErrorByDisplacement(const std::vector<GroundTruthRow>& truth,
                                                    const std::vector<FrameResult>& results,
                                                    const std::vector<std::string>& methods,
                                                    const cv::Point2d& rig_axis_mm);

// The table of the paper's Table 1: one row per method (vertical RMS = RMS of the v error,
// horizontal RMS = RMS of the u error, px; frames; lost; wrong box and axis RMS, deg, as in
// eval/metrics.h), then the paper's published row.
std::string FormatTable1(const ExperimentResult& result);

// Stage 1 per method (eval/metrics.h definitions): ok and lost frames, ok frames without
// ground truth (false ok), wrong boxes, appearances with the mean and max acquisition delay,
// losses while visible with the max reacquisition delay (frames), detector runs, and how
// often the compensated ROI box contains the whole projected drogue outline ("covered/frames"
// over the frames with a box whose drogue lies wholly inside both images).
std::string FormatStageOneTable(const ExperimentResult& result);
// Radial RMS (px) per displacement bin: one row per bin, one column per method.
std::string FormatDisplacementTable(const ExperimentResult& result);

}  // namespace drogue
