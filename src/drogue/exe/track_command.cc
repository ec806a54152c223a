// `drogue track`: the pipeline over a stream of stereo frames, one JSON line per frame.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "drogue/camera/calibration_io.h"
#include "drogue/dataset/dataset.h"
#include "drogue/dataset/results.h"
#include "drogue/eval/groundtruth_box.h"
#include "drogue/exe/commands.h"
#include "drogue/exe/flag_checks.h"
#include "drogue/exe/locate_flags.h"
#include "drogue/pipeline/sequence.h"
#include "drogue/pipeline/stage_one.h"
#include "drogue/util/error.h"
#include "drogue/util/progress.h"

namespace drogue {
namespace {

struct TrackArgs {
  std::string dir, calib, left_video, right_video;
  std::string out = "-";
  LocateFlags flags;
  SequenceOptions sequence;
  bool box_from_groundtruth = false;
  int loop = 1;
};

void RunTrack(TrackArgs& args) {
  args.sequence.locate = args.flags.ToOptions();
  const bool videos = !args.left_video.empty() || !args.right_video.empty();
  CheckInput(videos != !args.dir.empty(), "track: give either DIR or --left-video and --right-video");
  std::optional<Dataset> dataset;
  std::unique_ptr<FrameSource> source;
  if (videos) {
    CheckInput(!args.left_video.empty() && !args.right_video.empty() && !args.calib.empty(),
               "track: videos need --calib, --left-video and --right-video");
    CheckInput(args.loop == 1, "track: --loop needs a dataset directory");
    auto pair = std::make_unique<VideoPairSource>(ReadStereoRig(args.calib), args.left_video,
                                                  args.right_video);
    if (!pair->length_message().empty()) {
      std::fprintf(stderr, "track: %s\n", pair->length_message().c_str());
    }
    source = std::move(pair);
  } else {
    dataset = Dataset::Open(args.dir);
    CheckInput(dataset->num_frames() > 0, args.dir + ": no frames (NNNNNN.png) in left/ or right/");
    if (!dataset->pairing_message().empty()) {
      std::fprintf(stderr, "track: %s\n", dataset->pairing_message().c_str());
    }
    source = std::make_unique<DatasetSource>(*dataset, args.loop);
  }
  std::unique_ptr<BoxSource> boxes;
  if (args.box_from_groundtruth) {
    CheckInput(dataset.has_value(), "track: --box-from-groundtruth needs a dataset directory");
    CheckInput(!dataset->ground_truth().empty(),
               (std::filesystem::path(args.dir) / "groundtruth.csv").string() +
                   ": --box-from-groundtruth needs this file with at least one row");
    boxes = std::make_unique<GroundTruthBoxSource>(*dataset);
  } else {
    boxes = std::make_unique<StageOne>(StageOneOptions{});
  }
  ResultsWriter writer(args.out);
  Progress progress("track", std::max(source->num_frames(), 0));
  const SequenceSummary summary =
      RunSequence(args.sequence, *source, *boxes, writer, [&](const SequenceProgress& p) {
        if (!p.unreadable.empty()) progress.Note("skipped: " + p.unreadable);
        progress.Update(p.done);
      });
  writer.Commit();
  progress.Finish();
  std::fprintf(stderr, "track: %d frames, %d lost, %d unreadable, %d detector runs\n",
               summary.frames, summary.lost, summary.unreadable, summary.detections);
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
      "Runs the whole pipeline (detection, KCF tracking, stages 2-3) on a stream of stereo "
      "frames: a dataset directory (DIR/calib.yaml, DIR/left/, DIR/right/, optional "
      "DIR/groundtruth.csv) or two videos with --calib. Writes one JSON line per frame in the "
      "results format (unreadable frames are lost, with the reason, and the run goes on); a "
      "summary of lost frames, re-detections and per-stage times goes to stderr.");
  cmd->add_option("DIR", args->dir, "Dataset directory");
  cmd->add_option("--calib", args->calib, "Calibration file, for --left-video/--right-video");
  cmd->add_option("--left-video", args->left_video, "Left video (anything cv::VideoCapture reads)");
  cmd->add_option("--right-video", args->right_video, "Right video, frame-synchronized");
  cmd->add_option("--out", args->out, "Results file (JSON lines); - for stdout")
      ->capture_default_str();
  cmd->add_flag("--box-from-groundtruth", args->box_from_groundtruth,
                "Use a box around the ground-truth drogue instead of detection and tracking");
  cmd->add_option("--loop", args->loop,
                  "Play the dataset this many times (frame numbers repeat): a long run from a "
                  "short dataset, to watch memory and time per frame")
      ->check(IntegerIn(1, 1000000))
      ->capture_default_str();
  cmd->add_option_function<std::string>(
      "--filter",
      [args](const std::string& name) {
        CheckInput(name == "kalman" || name == "none", "--filter '" + name + "': expected kalman or none");
        args->sequence.filter = name == "kalman";
      },
      "Temporal filter of the 3D center and axis: none (default) or kalman (constant velocity, "
      "outlier gating; methods that give 3D)");
  args->flags.Add(*cmd);
  cmd->callback([args] { RunTrack(*args); });
}

}  // namespace drogue
