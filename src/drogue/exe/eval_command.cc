// `drogue eval DIR --results FILE.jsonl [--json]`: accuracy of results against DIR/groundtruth.csv.
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "drogue/eval/metrics.h"
#include "drogue/exe/commands.h"

namespace drogue {
namespace {

struct EvalArgs {
  std::string dir;
  std::string results_path;
  bool json = false;
};

void RunEval(const EvalArgs& args) {
  const EvalReport report = EvaluateFiles(args.dir, args.results_path);
  for (const MalformedLine& bad : report.malformed) {
    std::fprintf(stderr, "drogue eval: %s: line %d: malformed: %s\n", args.results_path.c_str(),
                 bad.line, bad.message.c_str());
  }
  for (const MethodMetrics& m : report.methods) {
    if (m.missing_frames.empty() && m.without_ground_truth_frames.empty() &&
        m.duplicate_frames.empty()) {
      continue;
    }
    std::fprintf(stderr,
                 "drogue eval: method '%s': %zu ground-truth frames missing, %zu results "
                 "without ground truth, %zu duplicates\n",
                 m.method.c_str(), m.missing_frames.size(), m.without_ground_truth_frames.size(),
                 m.duplicate_frames.size());
  }
  if (args.json) {
    std::cout << ToJson(report).dump(2) << "\n";
  } else {
    std::cout << FormatTable(report);
  }
}

}  // namespace

void AddEvalCommand(CLI::App& app) {
  auto args = std::make_shared<EvalArgs>();
  CLI::App* sub = app.add_subcommand(
      "eval",
      "Measures results against a dataset's ground truth (the paper's section 3 protocol). "
      "Joins FILE.jsonl (one JSON result per frame, as written by the pipeline or by any "
      "tool: only frame, status and, for ok, center_px are required, e.g. "
      "{\"frame\":0,\"status\":\"ok\",\"center_px\":[u,v]}; a line without method is "
      "named after the file) with DIR/groundtruth.csv by frame and prints, per method in the file: frames, lost, RMS of "
      "the u and v pixel error, bias, mean/median/95th-percentile/max radial error (px); where "
      "results carry center_mm, the RMS 3D and Z (optical-axis) error (mm); where they carry "
      "sigma_px, RMS(per-axis error)/RMS(sigma_px) (1 = calibrated confidence); where they "
      "carry an axis, the RMS/median/max angle to the true axis (deg). Stage 1: ok frames whose "
      "box does not contain the true center (wrong box), ok results on frames without ground "
      "truth (false ok), appearances of the drogue and the frames until it is found in its box "
      "(never acquired), losses while visible and the frames until ok again (never "
      "reacquired); definitions in eval/metrics.h. Lost frames "
      "count as lost, not in the errors. Results without ground truth, ground-truth frames "
      "without results, duplicates and malformed lines are counted and reported (details on "
      "stderr and in --json). Prints an aligned table, or with --json one JSON object.");
  sub->add_option("DIR", args->dir, "Dataset directory holding groundtruth.csv")->required();
  sub->add_option("--results", args->results_path, "Results file, JSON lines")->required();
  sub->add_flag("--json", args->json, "Print one JSON object instead of the table");
  sub->callback([args] { RunEval(*args); });
}

}  // namespace drogue
