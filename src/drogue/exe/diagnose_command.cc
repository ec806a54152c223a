// `drogue diagnose DIR --results F --scenario NAME [--seed N]`: the paper methods' stage
// budget (eval/budget.h) on a rendered dataset.
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "drogue/dataset/dataset.h"
#include "drogue/dataset/results.h"
#include "drogue/eval/budget.h"
#include "drogue/exe/commands.h"
#include "drogue/exe/flag_checks.h"
#include "drogue/sim/scenario_file.h"
#include "drogue/sim/scenario_library.h"
#include "drogue/util/error.h"

namespace drogue {
namespace {

struct DiagnoseArgs {
  std::string dir, results_path, scenario_name, scenario_file;
  std::uint64_t seed = 1;
  std::string figures_dir;
  std::vector<int> figure_frames;
};

void RunDiagnose(const DiagnoseArgs& args) {
  CheckInput(args.scenario_name.empty() != args.scenario_file.empty(),
             "diagnose: give one of --scenario and --scenario-file");
  const Scenario scenario = args.scenario_file.empty()
                                ? MakeNamedScenario(args.scenario_name, args.seed)
                                : LoadScenarioFile(args.scenario_file);
  const Dataset dataset = Dataset::Open(args.dir);
  const std::vector<FrameResult> results = ReadResults(args.results_path, nullptr);
  std::vector<std::string> methods;
  for (const FrameResult& r : results) {
    if (std::find(methods.begin(), methods.end(), r.method) == methods.end()) {
      methods.push_back(r.method);
    }
  }
  std::cout << FormatStageBudgetTable(ComputeStageBudget(scenario, dataset, results, methods));
  if (args.figures_dir.empty()) return;
  std::filesystem::create_directories(args.figures_dir);
  for (const FrameResult& r : results) {
    if (std::find(args.figure_frames.begin(), args.figure_frames.end(), r.frame) ==
        args.figure_frames.end()) {
      continue;
    }
    for (const std::string& path : PlotMidlinesAgainstTruth(scenario, dataset, r, args.figures_dir)) {
      std::cerr << "diagnose: " << path << "\n";
    }
  }
}

}  // namespace

void AddDiagnoseCommand(CLI::App& app) {
  auto args = std::make_shared<DiagnoseArgs>();
  CLI::App* sub = app.add_subcommand(
      "diagnose",
      "The stage-by-stage error budget of the paper methods in FILE.jsonl on DIR, a dataset "
      "rendered by `drogue render` or `drogue experiment` (OUT/data) from the scenario given "
      "(with the same seed; frame ids are scenario indices): each method runs again on its "
      "result's box and every intermediate is scored against the simulator's exact truth: "
      "matches, inliers, share of points per surface, wall coverage of the midline bands, RMS "
      "of the ring edges of stages 2 and 3, eq. 2 on the true edges beside the center found "
      "(definitions in src/drogue/eval/budget.h).");
  sub->add_option("dir", args->dir, "Dataset directory")->required();
  sub->add_option("--results", args->results_path, "Results JSON lines")->required();
  sub->add_option("--scenario", args->scenario_name, "Named scenario the dataset was rendered from");
  sub->add_option("--scenario-file", args->scenario_file, "Scenario file it was rendered from");
  sub->add_option("--seed", args->seed, "Seed of the named scenario")
      ->check(SeedFlag())
      ->capture_default_str();
  sub->add_option("--figures", args->figures_dir,
                  "Write the paper's Fig. 4 with the true edges (midline profile, double "
                  "Gaussian, stage-2, stage-3 and true ring edges) into this directory");
  sub->add_option("--figure-frames", args->figure_frames, "Frames of the figures (with --figures)")
      ->delimiter(',');
  sub->callback([args] { RunDiagnose(*args); });
}

}  // namespace drogue
