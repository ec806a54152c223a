// Breakdown curves (issue 12): each method's error and lost rate as one appearance factor
// grows, to see where it breaks. `drogue experiment --suite robustness`.
//
// For each factor of options.factors (all of SweepFactors(), sim/scenario_library.h, when
// empty: motion blur, defocus, noise, glare, JPEG) and each of its levels, the sweep scenario
// MakeSweepScenario(factor, level, options.seed) gives kSweepFramesPerLevel frames (the same
// poses at every level); options.frames_per_group of them (SampleExperimentFrames) are
// rendered, the levels of a factor into one dataset OUT/FACTOR/data, frame id =
// level index * kSweepFramesPerLevel + scenario index. Every method runs on it
// (RunExperimentMethods: the full pipeline, or the truth's box with box_from_groundtruth) into
// OUT/FACTOR/results.jsonl. Per factor, level and method (BreakdownByLevel):
//   frames        ground-truth frames of the level;
//   ok            those with an ok result (a method's first result of a frame counts);
//   lost          frames - ok (lost, or no result); lost_percent = 100 * lost / frames;
//   wrong         ok frames whose center is more than kWrongCenterPx from the truth;
//   rms_radial_px RMS of the radial error |center_px - truth| over the ok frames (the wrong
//                 ones included); absent when ok == 0.
// Figures: OUT/breakdown_FACTOR.png (gnuplot, eval/plot.h): the RMS (log scale) and the lost
// rate against the level, one curve per method; OUT/experiment.json holds every figure.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "drogue/dataset/groundtruth.h"
#include "drogue/dataset/results.h"
#include "drogue/eval/experiment.h"
#include "drogue/sim/scenario_library.h"

namespace drogue {

inline constexpr double kWrongCenterPx = 2;  // an ok center this far from the truth is wrong, px

static_assert(kSweepFramesPerLevel == kExperimentGroupSize,
              "a sweep level is a group of the experiment's frame sampling");

// The methods of the sweep when none are given: box, ellipse, paper-midpoint, stereo-model.
const std::vector<std::string>& RobustnessDefaultMethods();

struct LevelFigures {
  double level = 0;
  int frames = 0, ok = 0, lost = 0, wrong = 0;
  double lost_percent = 0;
  std::optional<double> rms_radial_px;
};

struct MethodCurve {
  std::string method;
  std::vector<LevelFigures> levels;  // the factor's levels, in order
};

struct FactorBreakdown {
  SweepFactor factor;
  std::vector<MethodCurve> methods;  // in options.methods order
};

struct RobustnessResult {
  bool success = false;
  int frames = 0;                        // frames rendered (and run per method), all factors
  std::vector<FactorBreakdown> factors;  // in options.factors order
  std::vector<std::string> plots;        // paths of the figures written
  std::vector<std::string> notes;        // what was skipped and why (gnuplot missing, ...)
  double render_s = 0, run_s = 0, total_s = 0;  // wall-clock, seconds
};

// The figures above per method and level: frame f belongs to level
// levels[f / kSweepFramesPerLevel]; results of frames beyond the levels or without ground
// truth are left out.
std::vector<MethodCurve> BreakdownByLevel(const std::vector<GroundTruthRow>& truth,
                                          const std::vector<FrameResult>& results,
                                          const std::vector<std::string>& methods,
                                          const std::vector<double>& levels);

// Runs the sweep described above (options.suite must be kRobustnessSuite). Throws InputError
// for bad options or an unwritable OUT; lost frames are figures, not errors.
RobustnessResult RunRobustness(const ExperimentOptions& options,
                               const ExperimentProgress& progress = {});

// What OUT/experiment.json holds: suite, seed, frames_per_level, box_from_groundtruth,
// wrong_center_px, methods, frames; per factor {factor, level_name, levels, methods: [{method,
// levels: [{level, frames, ok, lost, lost_percent, wrong, rms_radial_px (null when absent)}]}]};
// timing_s {render, run, total}, plots and notes.
nlohmann::json ToJson(const ExperimentOptions& options, const RobustnessResult& result);

// One table per factor: a row per level; per method the RMS (px), lost and wrong frames.
std::string FormatBreakdownTables(const RobustnessResult& result);

}  // namespace drogue
