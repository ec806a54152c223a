// `drogue train-detector`: renders the detector's training set with the simulator, trains
// the boosted detector (training/detector_training.h) and writes the model; then, or with
// --evaluate-only for an existing model, measures it on held-out renders and photographs
// and times detection and tracking on 1936×1456 frames.
#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "drogue/detect/detector.h"
#include "drogue/training/detector_training.h"
#include "drogue/exe/commands.h"
#include "drogue/exe/flag_checks.h"
#include "drogue/sim/renderer.h"
#include "drogue/sim/scenario_library.h"
#include "drogue/track/tracker.h"
#include "drogue/util/error.h"
#include "drogue/util/timer.h"

namespace drogue {
namespace {

// Upper limits of the count flags: far beyond a useful training (the defaults are 400
// renders, 400 trees, 3 rounds), low enough that a typo cannot start a run of days.
constexpr long long kMaxRenders = 100000;
constexpr long long kMaxTrees = 10000;
constexpr long long kMaxRounds = 100;

struct TrainDetectorArgs {
  std::string out;
  std::string model;
  bool evaluate_only = false;
  bool no_evaluate = false;
  DetectorTrainingOptions training;
  DetectorEvaluationOptions evaluation;
  int tracking_frames = 20;
  std::vector<double> thresholds = {10, 20, 30};
  int min_neighbors = DetectorOptions{}.min_neighbors;
};

// Times DrogueTracker::Update on the first frames of the `sequence` scenario, fed the true
// box after each frame (as the later stages would).
nlohmann::json TimeTracking(int frames) {
  const Scenario scenario = MakeNamedScenario("sequence", 1);
  frames = std::min(frames, static_cast<int>(scenario.frames.size()));
  DrogueTracker tracker({});
  double total_ms = 0, max_ms = 0;
  int tracked = 0;
  for (int i = 0; i < frames; ++i) {
    const StereoFrame frame = RenderScenarioFrame(scenario, i);
    if (i == 0) {
      tracker.Init(frame.left, frame.box_left_px);
      continue;
    }
    Timer timer;
    const TrackResult result = tracker.Update(frame.left);
    const double ms = timer.ElapsedMs();
    total_ms += ms;
    max_ms = std::max(max_ms, ms);
    if (!result.success) {
      tracker.Init(frame.left, frame.box_left_px);  // re-detection, here from the truth
      continue;
    }
    ++tracked;
    tracker.Correct(frame.box_left_px);
  }
  const int updates = std::max(1, frames - 1);
  return {{"frames", updates}, {"tracked", tracked}, {"mean_update_ms", total_ms / updates},
          {"max_update_ms", max_ms}};
}

void Run(const TrainDetectorArgs& args) {
  nlohmann::json out;
  std::string model_path = args.model;
  if (!args.evaluate_only) {
    CheckInput(!args.out.empty(), "train-detector: --out is required (or --evaluate-only)");
    args.training.Check();
    DetectorTrainingReport report;
    const BoostedModel model = TrainDetector(args.training, &report);
    WriteBoostedModel(model, args.out);
    model_path = args.out;
    out["training"] = {{"model", args.out},
                       {"seed", args.training.seed},
                       {"positives", report.positives},
                       {"negatives", report.negatives},
                       {"hard_negatives_per_round", report.hard_negatives},
                       {"trees", model.trees.size()},
                       {"render_seconds", report.render_seconds},
                       {"train_seconds", report.train_seconds}};
  }
  if (!args.no_evaluate) {
    DetectorOptions detector_options;
    detector_options.model_path = model_path;
    detector_options.min_neighbors = args.min_neighbors;
    const double default_threshold = detector_options.score_threshold;
    std::vector<double> thresholds = args.thresholds;
    thresholds.push_back(default_threshold);
    std::sort(thresholds.begin(), thresholds.end());
    thresholds.erase(std::unique(thresholds.begin(), thresholds.end()), thresholds.end());
    detector_options.score_threshold = thresholds.front();  // the others filter its output
    const std::unique_ptr<Detector> detector = CreateDetector(detector_options);
    const DetectorEvaluation e = EvaluateDetector(args.evaluation, *detector);
    // The figures on drogue renders at one threshold (of a suite, or of the held-out scenes).
    const auto render_metrics = [&](double threshold, const std::string& set) {
      const DetectorMetrics m = MetricsAt(e, threshold, args.evaluation.min_iou, set);
      nlohmann::json j = {{"score_threshold", threshold},
                          {"default", threshold == default_threshold},
                          {"drogue_renders", m.drogue_renders},
                          {"true_positives", m.true_positives},
                          {"false_positives", m.false_positives},
                          {"recall", m.recall},
                          {"precision", m.precision},
                          {"best_detection_recall", m.best_detection_recall},
                          {"mean_matched_iou", m.mean_matched_iou}};
      return std::make_pair(j, m);
    };
    nlohmann::json metrics = nlohmann::json::array();
    for (double threshold : thresholds) {
      auto [j, m] = render_metrics(threshold, "");
      j["empty_renders"] = m.empty_renders;
      j["empty_render_false_positives_per_image"] = m.empty_render_false_positives_per_image;
      j["held_out_photos"] = m.held_out_photos;
      j["held_out_photo_false_positives_per_image"] = m.held_out_photo_false_positives_per_image;
      j["training_photos"] = m.training_photos;
      j["training_photo_false_positives_per_image"] = m.training_photo_false_positives_per_image;
      metrics.push_back(j);
    }
    // The suites' frames, each suite apart: its figures and the frames it missed.
    nlohmann::json suites = nlohmann::json::object();
    for (const std::string& suite : args.evaluation.suites) {
      nlohmann::json suite_metrics = nlohmann::json::array();
      for (double threshold : thresholds) suite_metrics.push_back(render_metrics(threshold, suite).first);
      nlohmann::json missed = nlohmann::json::array();
      for (const EvaluatedImage& image : e.images) {
        if (image.set != suite || image.kind != EvaluatedImage::Kind::kDrogueRender) continue;
        bool found = false;
        for (size_t k = 0; k < image.scores.size(); ++k) {
          found |= image.scores[k] >= default_threshold && image.ious[k] >= args.evaluation.min_iou;
        }
        if (!found) missed.push_back(image.name);
      }
      suites[suite] = {{"seeds", {args.evaluation.suite_seed,
                                  args.evaluation.suite_seed + args.evaluation.suite_seeds - 1}},
                       {"metrics", suite_metrics},
                       {"missed_at_default_threshold", missed}};
    }
    nlohmann::json photo_false_positives = nlohmann::json::object();
    for (const EvaluatedImage& image : e.images) {
      const auto count = std::count_if(image.scores.begin(), image.scores.end(),
                                       [&](double s) { return s >= default_threshold; });
      if (image.set.empty() && image.kind != EvaluatedImage::Kind::kDrogueRender && count > 0) {
        photo_false_positives[image.name] = count;
      }
    }
    out["evaluation"] = {
        {"model", model_path.empty() ? DefaultDetectorModelPath() : model_path},
        {"seed", args.evaluation.seed},
        {"min_iou", args.evaluation.min_iou},
        {"min_neighbors", args.min_neighbors},
        {"metrics", metrics},
        {"suites", suites},
        {"false_positives_at_default_threshold", photo_false_positives},
        {"mean_detect_ms", e.mean_detect_ms},
        {"max_detect_ms", e.max_detect_ms}};
    if (args.tracking_frames > 1) out["tracking"] = TimeTracking(args.tracking_frames);
  }
  std::printf("%s\n", out.dump(2).c_str());
}

}  // namespace

void AddTrainDetectorCommand(CLI::App& app) {
  auto args = std::make_shared<TrainDetectorArgs>();
  args->evaluation.photo_dir = OpenCvSamplesDir();
  CLI::App* cmd = app.add_subcommand(
      "train-detector",
      "Train the boosted drogue detector on simulator renders and write the model; then "
      "evaluate it. Positives: renders of the drogue at 1.5-4 m, attitudes up to 15 deg, random "
      "light, sensor and backgrounds; negatives: renders without it, background windows and "
      "opencv-doc photographs, plus hard negatives mined by bootstrapping. The evaluation "
      "uses held-out seeds, poses and backgrounds (recall and precision at IoU >= 0.5), "
      "the frames of the realistic and hard scenarios at held-out seeds (each apart), "
      "counts false positives on every opencv-doc photograph, and times detection and "
      "tracking per 1936x1456 frame. Prints one JSON object.");
  cmd->add_option("--out", args->out, "Where to write the model (.yaml or .yaml.gz)");
  cmd->add_option("--seed", args->training.seed, "Seed of every random draw of the training")
      ->check(SeedFlag())
      ->capture_default_str();
  cmd->add_option("--positives", args->training.positive_renders,
                  "Training renders with the drogue")
      ->check(IntegerIn(1, kMaxRenders))
      ->capture_default_str();
  cmd->add_option("--negatives", args->training.negative_renders,
                  "Training renders without the drogue")
      ->check(IntegerIn(0, kMaxRenders))
      ->capture_default_str();
  cmd->add_option("--appearance-fraction", args->training.scenes.appearance_fraction,
                  "Training renders with the realistic scenario's randomized appearance, "
                  "fraction")
      ->check(NumberIn(0, 1))
      ->capture_default_str();
  cmd->add_option("--trees", args->training.boost.num_trees, "Boosted trees")
      ->check(IntegerIn(1, kMaxTrees))
      ->capture_default_str();
  cmd->add_option("--depth", args->training.boost.max_depth, "Levels of each boosted tree")
      ->check(IntegerIn(1, 8))
      ->capture_default_str();
  cmd->add_option("--rounds", args->training.bootstrap_rounds, "Hard-negative mining rounds")
      ->check(IntegerIn(0, kMaxRounds))
      ->capture_default_str();
  cmd->add_option("--photo-scales", args->training.photo_scales,
                  "Sizes at which the training photographs are negatives, factors")
      ->delimiter(',')
      ->check(NumberIn(0.1, 10))
      ->capture_default_str();
  cmd->add_flag("--evaluate-only", args->evaluate_only,
                "Only evaluate the model given by --model (default: the committed one)");
  cmd->add_option("--model", args->model, "Model to evaluate with --evaluate-only");
  cmd->add_flag("--no-evaluate", args->no_evaluate, "Train only");
  cmd->add_option("--eval-seed", args->evaluation.seed, "Seed of the held-out renders")
      ->check(SeedFlag())
      ->capture_default_str();
  cmd->add_option("--eval-positives", args->evaluation.positive_renders,
                  "Held-out renders with the drogue")
      ->check(IntegerIn(0, kMaxRenders))
      ->capture_default_str();
  cmd->add_option("--eval-negatives", args->evaluation.negative_renders,
                  "Held-out renders without the drogue")
      ->check(IntegerIn(0, kMaxRenders))
      ->capture_default_str();
  cmd->add_option("--suites", args->evaluation.suites,
                  "Named scenarios whose frames are evaluated, each apart ('' = none)")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--suite-seed", args->evaluation.suite_seed,
                  "First seed of the suites' renders")
      ->check(SeedFlag())
      ->capture_default_str();
  cmd->add_option("--suite-seeds", args->evaluation.suite_seeds, "Seeds per suite")
      ->check(IntegerIn(0, kMaxRenders))
      ->capture_default_str();
  cmd->add_option("--photos", args->evaluation.photo_dir,
                  "Directory of photographs without a drogue ('' = none)")
      ->capture_default_str();
  cmd->add_option("--thresholds", args->thresholds,
                  "Score thresholds to report besides the detector's default")
      ->delimiter(',')
      ->check(NumberIn(-1e9, 1e9))
      ->capture_default_str();
  cmd->add_option("--min-neighbors", args->min_neighbors,
                  "Neighbouring windows a detection needs in the evaluation (0 = none)")
      ->check(IntegerIn(0, 1000))
      ->capture_default_str();
  cmd->add_option("--tracking-frames", args->tracking_frames,
                  "Frames of the 'sequence' scenario for the tracking time (0 = skip)")
      ->check(IntegerIn(0, kMaxRenders))
      ->capture_default_str();
  cmd->callback([args] {
    std::vector<std::string>& suites = args->evaluation.suites;
    suites.erase(std::remove(suites.begin(), suites.end(), ""), suites.end());
    Run(*args);
  });
}

}  // namespace drogue
