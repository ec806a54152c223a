// `drogue track`: the pipeline over a stream of stereo frames, one JSON line per frame.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "drogue/camera/calibration_import.h"
#include "drogue/dataset/dataset.h"
#include "drogue/dataset/results.h"
#include "drogue/eval/groundtruth_box.h"
#include "drogue/exe/commands.h"
#include "drogue/exe/flag_checks.h"
#include "drogue/exe/locate_flags.h"
#include "drogue/pipeline/overlay.h"
#include "drogue/pipeline/realtime.h"
#include "drogue/pipeline/sequence.h"
#include "drogue/pipeline/stage_one.h"
#include "drogue/util/error.h"
#include "drogue/util/progress.h"

namespace drogue {
namespace {

// Frames read ahead of the one processed (PrefetchSource).
constexpr int kPrefetchDepth = 2;

struct TrackArgs {
  std::string dir, calib, calib_right, left_video, right_video, left_glob, right_glob;
  std::string out = "-";
  LocateFlags flags;
  SequenceOptions sequence;
  bool box_from_groundtruth = false;
  bool realtime = false;
  double play_fps = 0;
  std::string overlay;
  double overlay_fps = 10;
  int loop = 1;
};

void RunTrack(TrackArgs& args) {
  args.sequence.locate = args.flags.ToOptions();
  const bool videos = !args.left_video.empty() || !args.right_video.empty();
  const bool globs = !args.left_glob.empty() || !args.right_glob.empty();
  CheckInput(videos + globs + !args.dir.empty() == 1,
             "track: give one of DIR, --left-video and --right-video, --left-glob and --right-glob");
  const auto calibration = [&] {
    CheckInput(!args.calib.empty(), "track: " + (args.dir.empty() ? std::string("this input")
                                                                   : args.dir) + " needs --calib");
    return LoadAnyCalibration(args.calib, args.calib_right);
  };
  const auto report = [](const std::string& message) {
    if (!message.empty()) std::fprintf(stderr, "track: %s\n", message.c_str());
  };
  std::optional<Dataset> dataset;
  std::unique_ptr<FrameSource> source;
  if (videos) {
    CheckInput(!args.left_video.empty() && !args.right_video.empty(),
               "track: videos need both --left-video and --right-video");
    auto pair = std::make_unique<VideoPairSource>(calibration(), args.left_video, args.right_video);
    report(pair->length_message());
    source = std::move(pair);
  } else if (globs) {
    CheckInput(!args.left_glob.empty() && !args.right_glob.empty(),
               "track: give both --left-glob and --right-glob");
    Recording recording = GlobRecording(args.left_glob, args.right_glob);
    report(recording.pairing_message);
    source = std::make_unique<RecordingSource>(calibration(), std::move(recording));
  } else if (IsEurocRecording(args.dir)) {
    Recording recording = OpenEurocRecording(args.dir);
    report(recording.pairing_message);
    source = std::make_unique<RecordingSource>(calibration(), std::move(recording));
  } else {
    dataset = Dataset::Open(args.dir);
    CheckInput(dataset->num_frames() > 0, args.dir + ": no frames (NNNNNN.png) in left/ or right/");
    report(dataset->pairing_message());
    source = std::make_unique<DatasetSource>(*dataset, args.loop);
  }
  CheckInput(args.loop == 1 || dataset, "--loop: needs a dataset directory");
  CheckInput(args.play_fps == 0 || args.realtime, "--play-fps: needs --realtime");
  // Live mode reads on its own thread, keeping only the newest frame; otherwise the next
  // frames are read while this one is processed (the first ones while the detector and the
  // rectification maps are loaded).
  std::unique_ptr<RealtimeSource> live;
  std::unique_ptr<PrefetchSource> prefetch;
  if (args.realtime) {
    live = std::make_unique<RealtimeSource>(*source, args.play_fps);
  } else {
    prefetch = std::make_unique<PrefetchSource>(*source, kPrefetchDepth);
  }
  FrameSource& frames = live ? static_cast<FrameSource&>(*live) : *prefetch;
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
  std::optional<OverlayWriter> overlay;
  if (!args.overlay.empty()) overlay.emplace(args.overlay, args.overlay_fps);
  Progress progress("track", std::max(source->num_frames(), 0));
  const SequenceSummary summary =
      RunSequence(args.sequence, frames, *boxes, writer, [&](const SequenceProgress& p) {
        if (!p.unreadable.empty()) progress.Note("skipped: " + p.unreadable);
        if (overlay) overlay->Add(p.frame->left, *p.result, frames.rig());
        progress.Update(p.done);
      });
  writer.Commit();
  if (overlay) overlay->Commit();
  progress.Finish();
  std::fprintf(stderr, "track: %d frames, %d lost, %d unreadable, %d detector runs%s\n",
               summary.frames, summary.lost, summary.unreadable, summary.detections,
               live ? (", " + std::to_string(live->dropped()) + " dropped").c_str() : "");
  std::fprintf(stderr, "  %.2f s wall, %.1f frames/s\n", summary.wall_s,
               summary.wall_s > 0 ? summary.frames / summary.wall_s : 0.0);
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
      "DIR/groundtruth.csv), an EuRoC/ASL recording (DIR/mav0/cam0/data.csv, cam0/data/*.png, "
      "the same for cam1; pairs matched by timestamp, carried as timestamp_ns; with --calib), "
      "two shell patterns of images with --calib, or two videos with --calib. Writes one JSON line per frame in the "
      "results format (unreadable frames are lost, with the reason, and the run goes on; "
      "the next frames are read while one is processed); a summary of lost frames, "
      "re-detections, wall time, frames/s, per-stage times and latency goes to stderr.");
  cmd->add_option("DIR", args->dir, "Dataset directory");
  cmd->add_option("--calib", args->calib,
                  std::string(kCalibHelp) + ", for --left-video/--right-video");
  cmd->add_option("--calib-right", args->calib_right, kCalibRightHelp);
  cmd->add_option("--left-video", args->left_video, "Left video (anything cv::VideoCapture reads)");
  cmd->add_option("--left-glob", args->left_glob,
                  "Shell pattern (quoted) of the left images, e.g. 'L/*.png'; paired with "
                  "--right-glob's by sorted name; needs --calib");
  cmd->add_option("--right-glob", args->right_glob, "Shell pattern of the right images");
  cmd->add_option("--right-video", args->right_video, "Right video, frame-synchronized");
  cmd->add_option("--out", args->out, "Results file (JSON lines); - for stdout")
      ->capture_default_str();
  cmd->add_flag("--realtime", args->realtime,
                "Live mode: read the input on its own thread and always process the newest "
                "frame, dropping those that arrive while the pipeline is busy (frame ids keep "
                "the input's numbering, so drops show as gaps); each line gets latency_ms, from "
                "the frame's arrival to its result; the summary counts the drops");
  cmd->add_option("--play-fps", args->play_fps,
                  "With --realtime: deliver a video file's or dataset's frames at this rate, as "
                  "a live camera would (0: as fast as the input is read)")
      ->check(NumberIn(0, 10000))
      ->capture_default_str();
  cmd->add_option("--overlay", args->overlay,
                  "Annotated left frames: a .avi (Motion JPEG) or .mp4 video, or a directory of "
                  "PNGs (a name without extension): box, center (red dot) with a circle of 3 "
                  "sigma_px, axis, status and confidence; lost frames with a red border");
  cmd->add_option("--overlay-fps", args->overlay_fps, "Frame rate of the --overlay video")
      ->check(NumberIn(0.1, 1000))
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
