// `drogue experiment`: the paper's Table 1 on the simulator (eval/experiment.h), or the
// breakdown curves (--suite robustness, eval/robustness.h).
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "drogue/center/estimator.h"
#include "drogue/eval/experiment.h"
#include "drogue/eval/robustness.h"
#include "drogue/exe/commands.h"
#include "drogue/exe/flag_checks.h"
#include "drogue/util/progress.h"

namespace drogue {
namespace {

struct ExperimentArgs {
  ExperimentOptions options;
  bool json = false;
};

// Runs `run` (RunExperiment or RunRobustness) with a progress bar on stderr, then prints its
// notes and times there. The dataset and results inside are written atomically
// (dataset/dataset.h, results.h); a failed run also removes the output directory if it made it.
template <typename Result, typename Run>
Result RunWithProgress(const ExperimentOptions& options, const Run& run) {
  options.Check();
  std::unique_ptr<Progress> bar;
  std::string current;
  const bool out_existed = std::filesystem::exists(options.out_dir);
  Result result;
  try {
    result = run(options, [&](const std::string& stage, int done, int total) {
      if (stage != current) {
        bar = std::make_unique<Progress>(stage, total);
        current = stage;
      }
      bar->Update(done);
    });
  } catch (...) {
    std::error_code error;
    if (!out_existed) std::filesystem::remove_all(options.out_dir, error);
    throw;
  }
  bar.reset();
  for (const std::string& note : result.notes) std::fprintf(stderr, "experiment: %s\n", note.c_str());
  std::fprintf(stderr, "experiment: %d frames, render %.1f s, run %.1f s, total %.1f s; %s/experiment.json\n",
               result.frames, result.render_s, result.run_s, result.total_s,
               options.out_dir.c_str());
  return result;
}

void RunRobustnessCommand(const ExperimentArgs& args) {
  const RobustnessResult result = RunWithProgress<RobustnessResult>(
      args.options, [](const ExperimentOptions& o, const ExperimentProgress& p) {
        return RunRobustness(o, p);
      });
  if (args.json) {
    std::cout << ToJson(args.options, result).dump(2) << "\n";
  } else {
    std::cout << "suite " << args.options.suite << ", seed " << args.options.seed << ", "
              << args.options.frames_per_group << " frames per level\n"
              << FormatBreakdownTables(result);
  }
}

void RunExperimentCommand(const ExperimentArgs& args) {
  if (args.options.suite == kRobustnessSuite) return RunRobustnessCommand(args);
  const ExperimentResult result = RunWithProgress<ExperimentResult>(
      args.options, [](const ExperimentOptions& o, const ExperimentProgress& p) {
        return RunExperiment(o, p);
      });
  if (args.json) {
    std::cout << ToJson(args.options, result).dump(2) << "\n";
  } else {
    std::cout << "suite " << args.options.suite << ", seed " << args.options.seed << "\n"
              << FormatTable1(result) << "\n"
              << FormatStageBudgetTable(result.budget) << "\n"
              << FormatStageOneTable(result) << "\n"
              << FormatDisplacementTable(result);
  }
}

}  // namespace

void AddExperimentCommand(CLI::App& app) {
  auto args = std::make_shared<ExperimentArgs>();
  args->options.out_dir = "experiment";
  CLI::App* sub = app.add_subcommand(
      "experiment",
      "Reproduces the paper's accuracy evaluation (section 3.3, Table 1) on the simulator. "
      "Renders the suite's scenario once into OUT/data (a dataset directory), runs every "
      "method on those very frames through the full pipeline (detection and tracking "
      "included; --box-from-groundtruth gives stages 2-3 the ground-truth box), writes all "
      "results to OUT/results.jsonl and measures them against the ground truth. Prints the "
      "Table 1 figures per method (RMS of the vertical (v) and horizontal (u) pixel error, "
      "lost frames) beside the paper's published 0.47 / 0.78 px, and the radial RMS error "
      "per bin of lateral displacement max(|X|,|Y|) from the rig axis, with each method's "
      "improvement over the first one per bin. Writes OUT/experiment.json (every figure, "
      "timing) and PNG figures: error_vs_displacement.png, depth_map.png (Fig. 3), "
      "midline_horizontal/vertical.png (Fig. 4), center_overlay.png and "
      "center_overlay_drogue.png (Fig. 5), frame_debug/ (the pipeline's debug pictures) of "
      "the frame with the largest displacement; the charts need gnuplot (skipped with a "
      "note without it). Progress on stderr. --suite robustness instead sweeps motion blur, "
      "defocus, image noise, glare and JPEG quality (--factors), 5 levels each, "
      "--frames-per-group frames per level (the same poses at every level), runs the methods "
      "(default box, ellipse, paper-midpoint, stereo-model) on each factor's dataset "
      "OUT/FACTOR/data (results OUT/FACTOR/results.jsonl) and prints per factor and level "
      "each method's radial RMS error, lost and wrong (> 2 px off) frames; figures "
      "breakdown_FACTOR.png (RMS and lost rate against the level); levels in "
      "src/drogue/sim/scenario_library.h.");
  sub->add_option("--out", args->options.out_dir, "Output directory (created)")
      ->capture_default_str();
  std::string names;
  for (const std::string& n : CenterMethodNames()) names += (names.empty() ? "" : ", ") + n;
  auto* methods = sub->add_option("--methods", args->options.methods,
                                  "Comma-separated center methods, the first one the reference "
                                  "of the improvement ratios (known: " + names +
                                      "; robustness default: box,ellipse,paper-midpoint,"
                                      "stereo-model)")
                      ->delimiter(',')
                      ->capture_default_str();
  std::string factors;
  for (const SweepFactor& f : SweepFactors()) factors += (factors.empty() ? "" : ",") + f.name;
  sub->add_option("--factors", args->options.factors,
                  "Suite robustness: comma-separated factors to sweep (default all: " + factors +
                      ")")
      ->delimiter(',');
  sub->add_option("--frames-per-group", args->options.frames_per_group,
                  "Frames sampled evenly from each group of 10 scenario frames (1..10; robustness: "
                  "frames per level)")
      ->check(IntegerIn(1, 10))
      ->capture_default_str();
  sub->add_option("--suite", args->options.suite,
                  "Scenario: paper (10 groups of horizontal/vertical sweeps at 1850..2150 mm, "
                  "100 frames) or hard (40 frames: attitude +-15 deg, 1.5..4 m, strong noise, "
                  "blur, light changes); any named scenario of `drogue render` works; "
                  "robustness: the breakdown sweeps")
      ->capture_default_str();
  sub->add_option("--seed", args->options.seed, "Seed of the scenario's noise and random poses")
      ->check(SeedFlag())
      ->capture_default_str();
  sub->add_flag("--box-from-groundtruth", args->options.box_from_groundtruth,
                "Give stages 2-3 a box around the ground-truth drogue instead of running stage 1 "
                "(detection and KCF tracking)");
  sub->add_flag("--no-plots", [args](int) { args->options.plots = false; },
                "Write no PNG figures");
  sub->add_flag("--json", args->json, "Print experiment.json on stdout instead of the tables");
  sub->callback([args, methods] {
    if (args->options.suite == kRobustnessSuite && methods->count() == 0) {
      args->options.methods = RobustnessDefaultMethods();
    }
    RunExperimentCommand(*args);
  });
}

}  // namespace drogue
