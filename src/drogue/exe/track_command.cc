// `drogue track`: the pipeline over a dataset's frames, one JSON line per frame.
#include <cstdio>
#include <memory>
#include <string>

#include "drogue/dataset/dataset.h"
#include "drogue/dataset/results.h"
#include "drogue/exe/commands.h"
#include "drogue/exe/locate_flags.h"
#include "drogue/pipeline/sequence.h"
#include "drogue/util/progress.h"

namespace drogue {
namespace {

struct TrackArgs {
  std::string dir;
  std::string out = "-";
  LocateFlags flags;
  SequenceOptions sequence;
};

void RunTrack(TrackArgs& args) {
  args.sequence.locate = args.flags.ToOptions();
  const Dataset dataset = Dataset::Open(args.dir);
  ResultsWriter writer(args.out);
  Progress progress("track", dataset.num_frames());
  const SequenceSummary summary = RunSequence(args.sequence, dataset, writer,
                                              [&](int done, int) { progress.Update(done); });
  progress.Finish();
  std::fprintf(stderr, "track: %d frames, %d lost, %d unreadable\n", summary.frames, summary.lost,
               summary.skipped);
  for (const auto& [stage, t] : summary.timing) {
    std::fprintf(stderr, "  %-8s median %8.2f ms   p95 %8.2f ms\n", stage.c_str(), t.median_ms,
                 t.p95_ms);
  }
}

}  // namespace

void AddTrackCommand(CLI::App& app) {
  auto args = std::make_shared<TrackArgs>();
  CLI::App* cmd = app.add_subcommand(
      "track",
      "Runs the pipeline on every frame of a dataset directory (DIR/calib.yaml, DIR/left/, "
      "DIR/right/, optional DIR/groundtruth.csv) and writes one JSON line per frame in the "
      "results format; a summary of lost frames and per-stage times goes to stderr.");
  cmd->add_option("DIR", args->dir, "Dataset directory")->required();
  cmd->add_option("--out", args->out, "Results file (JSON lines); - for stdout")
      ->capture_default_str();
  cmd->add_flag("--box-from-groundtruth", args->sequence.box_from_groundtruth,
                "Use a box around the ground-truth drogue instead of detection and tracking");
  args->flags.Add(*cmd);
  cmd->callback([args] { RunTrack(*args); });
}

}  // namespace drogue
