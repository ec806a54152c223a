#include "drogue/training/detector_training.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "drogue/detect/channel_features.h"
#include "drogue/sim/drogue_model.h"
#include "drogue/sim/renderer.h"
#include "drogue/sim/scenario.h"
#include "drogue/sim/scenario_library.h"
#include "drogue/sim/sensor.h"
#include "drogue/util/error.h"
#include "drogue/util/image.h"
#include "drogue/util/progress.h"
#include "drogue/util/timer.h"

namespace drogue {
namespace {

// SplitMix64 step: independent streams from (seed, key) pairs.
std::uint64_t Mix(std::uint64_t a, std::uint64_t b) {
  std::uint64_t z = a + 0x9e3779b97f4a7c15ULL * (b + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

cv::Rect2d SquareAround(const cv::Rect2d& box) {
  const double side = std::max(box.width, box.height);
  return {box.x + box.width / 2 - side / 2, box.y + box.height / 2 - side / 2, side, side};
}

cv::Point2d Center(const cv::Rect2d& box) {
  return {box.x + box.width / 2, box.y + box.height / 2};
}

// Appends `count` random windows of `gray` (object side log-uniform in the scan's range,
// in this image's pixels) that overlap `box` (if any) by at most kNegativeIou.
void AddRandomNegatives(const cv::Mat& gray, const std::optional<cv::Rect2d>& box, int count,
                        double min_side_px, double max_side_px, cv::RNG& rng, cv::Mat* rows) {
  max_side_px = std::min(max_side_px, std::min(gray.cols, gray.rows) * double(kObjectPx) /
                                          kWindowPx);
  if (max_side_px < min_side_px) return;
  std::vector<float> features(kNumFeatures);
  for (int k = 0; k < count; ++k) {
    const double side =
        min_side_px * std::pow(max_side_px / min_side_px, rng.uniform(0.0, 1.0));
    const cv::Point2d center(rng.uniform(side / 2, gray.cols - side / 2),
                             rng.uniform(side / 2, gray.rows - side / 2));
    const cv::Rect2d window(center.x - side / 2, center.y - side / 2, side, side);
    if (box && IntersectionOverUnion(window, *box) > kNegativeIou) continue;
    CropWindowFeatures(gray, center, side, false, features.data());
    rows->push_back(cv::Mat(1, kNumFeatures, CV_32F, features.data()));
  }
}

}  // namespace

const std::vector<std::string>& HeldOutBackgrounds() {
  static const std::vector<std::string> names = {"aero1.jpg", "board.jpg", "graf1.png",
                                                 "leuvenA.jpg", "messi5.jpg"};
  return names;
}

const std::vector<std::string>& TrainingPhotos() {
  // The training backgrounds, photos with circles and rings (ellipses, blobs, smarties,
  // fruit), a chessboard and textures; none resembles a held-out background.
  static const std::vector<std::string> names = {
      "building.jpg",   "home.jpg",        "stuff.jpg",      "fruits.jpg",
      "baboon.jpg",     "apple.jpg",       "butterfly.jpg",  "ellipses.jpg",
      "detect_blob.png", "smarties.png",   "left01.jpg",     "starry_night.jpg",
      "HappyFish.jpg",  "pic1.png",        "text_defocus.jpg", "squirrel_cls.jpg",
      "basketball1.png", "box_in_scene.png", "chicky_512.png", "orange.jpg"};
  return names;
}

void SceneOptions::Check() const {
  CheckInput(min_distance_mm > 0, "SceneOptions.min_distance_mm must be > 0");
  CheckInput(max_distance_mm >= min_distance_mm,
             "SceneOptions.max_distance_mm must be >= min_distance_mm");
  CheckInput(max_attitude_deg >= 0 && max_attitude_deg < 80,
             "SceneOptions.max_attitude_deg must be in [0, 80)");
  CheckInput(supersampling >= 1 && supersampling <= 16,
             "SceneOptions.supersampling must be in [1, 16]");
  CheckInput(appearance_fraction >= 0 && appearance_fraction <= 1,
             "SceneOptions.appearance_fraction must be in [0, 1]");
}

DetectorScene RenderDetectorScene(const SceneOptions& options, bool with_drogue, bool held_out,
                                  std::uint64_t seed, int index) {
  options.Check();
  static const StereoRig rig = PaperRig();
  cv::RNG rng(Mix(Mix(seed, held_out ? 2 : 1), static_cast<std::uint64_t>(index)));
  // The randomized appearance draws from a stream of its own: the other draws stay those of
  // a scene without it.
  std::mt19937_64 appearance_rng(Mix(Mix(seed, held_out ? 9 : 8), static_cast<std::uint64_t>(index)));
  const bool randomized = options.appearance_fraction > 0 &&
                          std::uniform_real_distribution<double>(0, 1)(appearance_rng) <
                              options.appearance_fraction;
  DrogueModel model;
  model.texture_seed = rng.next();
  if (randomized) RandomizeDrogueAppearance(appearance_rng, &model);

  const std::vector<std::string>& photos = held_out ? HeldOutBackgrounds() : TrainingPhotos();
  BackgroundOptions background;
  const int pick = rng.uniform(0, static_cast<int>(photos.size()) + 1);
  background.image = pick < static_cast<int>(photos.size()) ? photos[pick] : "";
  background.seed = Mix(seed, held_out ? 1000 + index : index);
  background.distance_mm = rng.uniform(4500.0, 10000.0);
  background.mm_per_texel = rng.uniform(2.0, 8.0);
  background.offset_mm = {rng.uniform(-3000.0, 0.0), rng.uniform(-3000.0, 0.0)};
  background.brightness = rng.uniform(0.5, 1.0);

  Lighting lighting;
  lighting.direction_to_light_in_left = {rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0),
                                         -rng.uniform(0.5, 1.5)};
  lighting.directional = rng.uniform(0.4, 0.9);
  lighting.ambient = rng.uniform(0.2, 0.5);

  SensorOptions sensor;
  sensor.blur_sigma_px = rng.uniform(0.3, 1.0);
  sensor.gain_left = rng.uniform(0.8, 1.2);
  sensor.read_noise_gray = rng.uniform(0.5, 3.0);

  std::optional<DroguePose> pose;
  if (with_drogue) {
    // Draw until the whole drogue is inside both images (the rig axis always fits).
    for (int attempt = 0; attempt < 100; ++attempt) {
      const double z = rng.uniform(options.min_distance_mm, options.max_distance_mm);
      const double half_w = z * (rig.image_size.width / 2.0) / rig.K1(0, 0);
      const double half_h = z * (rig.image_size.height / 2.0) / rig.K1(1, 1);
      const cv::Vec3d position(rng.uniform(-half_w, half_w), rng.uniform(-half_h, half_h), z);
      const DroguePose candidate =
          FacingPose(position, rng.uniform(-options.max_attitude_deg, options.max_attitude_deg),
                     rng.uniform(-options.max_attitude_deg, options.max_attitude_deg),
                     rng.uniform(0.0, 360.0));
      if (ProjectDrogueBoxes(rig, model, candidate).inside_images || attempt == 99) {
        pose = attempt == 99 ? FacingPose({-117, 0, z}) : candidate;
        break;
      }
    }
  }
  DetectorScene scene;
  if (randomized) {
    // One frame of a scenario, rendered as the `realistic` one is (motion blur, defocus).
    Scenario scenario;
    scenario.rig = rig;
    scenario.model = model;
    scenario.render.supersampling = options.supersampling;
    scenario.seed = Mix(Mix(seed, held_out ? 7 : 5), static_cast<std::uint64_t>(index));
    ScenarioFrame& frame = scenario.frames.emplace_back();
    frame.drogue_visible = pose.has_value();
    if (pose) frame.pose = *pose;
    RandomizeAppearance(appearance_rng, &frame);
    if (frame.background.type != "sky") frame.background = background;  // this set's photos
    const StereoFrame rendered = RenderScenarioFrame(scenario, 0);
    scene.left_gray_full = rendered.left;
    if (with_drogue) scene.box_full_px = rendered.box_left_px;
    return scene;
  }
  RenderOptions render;
  render.supersampling = options.supersampling;
  const StereoFrame frame =
      RenderStereo(render, rig, model, pose, MakeBackground(background), lighting);
  scene.left_gray_full = ApplySensor(sensor, frame.left_radiance, Camera::kLeft,
                                     Mix(seed, held_out ? 7 : 5), index);
  if (with_drogue) scene.box_full_px = frame.box_left_px;
  return scene;
}

void CropWindowFeatures(const cv::Mat& gray, cv::Point2d center_px, double object_side_px,
                        bool mirror, float* features) {
  constexpr int kPadPx = 8;  // level px of context around the window (gradients, norm)
  constexpr int kCropPx = kWindowPx + 2 * kPadPx;
  const double f = object_side_px / kObjectPx;  // gray px per level px
  const double half = kCropPx / 2.0 * f;
  const cv::Rect crop(cvFloor(center_px.x - half), cvFloor(center_px.y - half),
                      cvCeil(2 * half) + 1, cvCeil(2 * half) + 1);
  const cv::Rect inside = crop & cv::Rect(0, 0, gray.cols, gray.rows);
  CheckInput(inside.area() > 0, "CropWindowFeatures: window outside the image");
  cv::Mat patch;
  cv::copyMakeBorder(gray(inside), patch, inside.y - crop.y, crop.br().y - inside.br().y,
                     inside.x - crop.x, crop.br().x - inside.br().x, cv::BORDER_REPLICATE);
  const cv::Size level_size(std::max(kWindowPx, cvRound(crop.width / f)),
                            std::max(kWindowPx, cvRound(crop.height / f)));
  cv::Mat level;
  cv::resize(patch, level, level_size, 0, 0, f > 1 ? cv::INTER_AREA : cv::INTER_LINEAR);
  const double sx = static_cast<double>(crop.width) / level_size.width;
  const double sy = static_cast<double>(crop.height) / level_size.height;
  int x0 = std::clamp(cvRound((center_px.x - kWindowPx / 2.0 * f - crop.x) / sx), 0,
                      level_size.width - kWindowPx);
  const int y0 = std::clamp(cvRound((center_px.y - kWindowPx / 2.0 * f - crop.y) / sy), 0,
                            level_size.height - kWindowPx);
  if (mirror) {
    cv::flip(level, level, 1);
    x0 = level_size.width - kWindowPx - x0;
  }
  WindowFeatures(ComputeChannels(level), x0, y0, features);
}

void DetectorTrainingOptions::Check() const {
  scenes.Check();
  boost.Check();
  scan.Check();
  CheckInput(positive_renders >= 1, "DetectorTrainingOptions.positive_renders must be >= 1");
  CheckInput(negative_renders >= 0, "DetectorTrainingOptions.negative_renders must be >= 0");
  CheckInput(jitters >= 1, "DetectorTrainingOptions.jitters must be >= 1");
  CheckInput(jitter_shift >= 0 && jitter_shift < 0.5,
             "DetectorTrainingOptions.jitter_shift must be in [0, 0.5)");
  CheckInput(jitter_scale >= 0 && jitter_scale < 0.5,
             "DetectorTrainingOptions.jitter_scale must be in [0, 0.5)");
  CheckInput(random_negatives_per_image >= 1,
             "DetectorTrainingOptions.random_negatives_per_image must be >= 1");
  CheckInput(bootstrap_rounds >= 0, "DetectorTrainingOptions.bootstrap_rounds must be >= 0");
  for (double scale : photo_scales) {
    CheckInput(scale > 0, "DetectorTrainingOptions.photo_scales must be > 0");
  }
  CheckInput(std::isfinite(mining_threshold),
             "DetectorTrainingOptions.mining_threshold must be finite");
  CheckInput(hard_negatives_per_round >= 1,
             "DetectorTrainingOptions.hard_negatives_per_round must be >= 1");
}

BoostedModel TrainDetector(const DetectorTrainingOptions& options,
                           DetectorTrainingReport* report) {
  options.Check();
  DetectorTrainingReport local_report;
  if (!report) report = &local_report;
  *report = {};
  Timer timer;
  const double s = options.scan.resize_scale;
  const double min_side = options.scan.min_box_px / s;
  const double max_side = options.scan.max_box_px / s;
  cv::RNG rng(Mix(options.seed, 3));

  // The training images as the detector sees them (reduced), and the drogue's box there.
  std::vector<cv::Mat> images;
  std::vector<std::optional<cv::Rect2d>> boxes;
  cv::Mat positives, negatives;
  std::vector<float> features(kNumFeatures);
  {
    const int total = options.positive_renders + options.negative_renders;
    Progress progress("detector: rendering the training set", total);
    for (int i = 0; i < total; ++i) {
      const bool with_drogue = i < options.positive_renders;
      const DetectorScene scene =
          RenderDetectorScene(options.scenes, with_drogue, false, options.seed, i);
      images.push_back(ReduceImage(scene.left_gray_full, options.scan.resize_scale));
      if (scene.box_full_px) {
        const cv::Rect2d& b = *scene.box_full_px;
        boxes.push_back(SquareAround({b.x / s, b.y / s, b.width / s, b.height / s}));
      } else {
        boxes.push_back(std::nullopt);
      }
      progress.Update(i + 1);
    }
  }
  for (const std::string& name : TrainingPhotos()) {
    const cv::Mat photo = cv::imread(OpenCvSamplesDir() + "/" + name, cv::IMREAD_GRAYSCALE);
    if (photo.empty()) continue;  // opencv-doc may lack a file; training goes on without it
    // At its own size and enlarged: finer structures at drogue scale.
    for (const double scale : options.photo_scales) {
      cv::Mat scaled;
      cv::resize(photo, scaled, {}, scale, scale, scale > 1 ? cv::INTER_LINEAR : cv::INTER_AREA);
      images.push_back(scaled);
      boxes.push_back(std::nullopt);
    }
  }
  report->render_seconds = timer.ElapsedMs() / 1000;

  for (size_t i = 0; i < images.size(); ++i) {
    if (boxes[i]) {
      const double side = boxes[i]->width;
      const cv::Point2d center = Center(*boxes[i]);
      for (int j = 0; j < options.jitters; ++j) {
        const double jitter_side =
            side * (1 + (j == 0 ? 0 : rng.uniform(-options.jitter_scale, options.jitter_scale)));
        const cv::Point2d shift =
            j == 0 ? cv::Point2d()
                   : cv::Point2d(rng.uniform(-options.jitter_shift, options.jitter_shift),
                                 rng.uniform(-options.jitter_shift, options.jitter_shift)) *
                         side;
        for (const bool mirror : {false, true}) {
          CropWindowFeatures(images[i], center + shift, jitter_side, mirror, features.data());
          positives.push_back(cv::Mat(1, kNumFeatures, CV_32F, features.data()));
        }
      }
    }
    AddRandomNegatives(images[i], boxes[i], options.random_negatives_per_image, min_side,
                       max_side, rng, &negatives);
  }
  report->positives = positives.rows;

  DetectorOptions mining_scan = options.scan;
  mining_scan.score_threshold = options.mining_threshold;
  Progress progress("detector: training", options.bootstrap_rounds + 1);
  BoostedModel model = TrainBoostedModel(options.boost, positives, negatives);
  for (int round = 0; round < options.bootstrap_rounds; ++round) {
    progress.Update(round + 1);
    cv::Mat hard;
    for (size_t i = 0; i < images.size(); ++i) {
      for (const Detection& d : ScanImage(model, mining_scan, images[i])) {
        if (boxes[i] && IntersectionOverUnion(d.box_full_px, *boxes[i]) > kNegativeIou) continue;
        CropWindowFeatures(images[i], Center(d.box_full_px), d.box_full_px.width, false,
                           features.data());
        hard.push_back(cv::Mat(1, kNumFeatures, CV_32F, features.data()));
      }
    }
    // A seeded random subset when there are too many.
    std::vector<int> order(hard.rows);
    for (int r = 0; r < hard.rows; ++r) order[r] = r;
    for (int r = hard.rows - 1; r > 0; --r) std::swap(order[r], order[rng.uniform(0, r + 1)]);
    order.resize(std::min<size_t>(order.size(), options.hard_negatives_per_round));
    for (int r : order) negatives.push_back(hard.row(r));
    report->hard_negatives.push_back(static_cast<int>(order.size()));
    if (order.empty()) break;
    model = TrainBoostedModel(options.boost, positives, negatives);
  }
  progress.Finish();
  report->negatives = negatives.rows;
  report->train_seconds = timer.ElapsedMs() / 1000 - report->render_seconds;
  return model;
}

void DetectorEvaluationOptions::Check() const {
  scenes.Check();
  CheckInput(positive_renders >= 0, "DetectorEvaluationOptions.positive_renders must be >= 0");
  CheckInput(negative_renders >= 0, "DetectorEvaluationOptions.negative_renders must be >= 0");
  CheckInput(min_iou > 0 && min_iou <= 1, "DetectorEvaluationOptions.min_iou must be in (0, 1]");
  CheckInput(photo_scale >= 1, "DetectorEvaluationOptions.photo_scale must be >= 1");
  CheckInput(suite_seeds >= 0, "DetectorEvaluationOptions.suite_seeds must be >= 0");
  const std::vector<std::string> names = NamedScenarioNames();
  for (const std::string& suite : suites) {
    CheckInput(std::find(names.begin(), names.end(), suite) != names.end(),
               "DetectorEvaluationOptions.suites: unknown scenario '" + suite + "'");
  }
}

DetectorEvaluation EvaluateDetector(const DetectorEvaluationOptions& options,
                                    const Detector& detector) {
  options.Check();
  DetectorEvaluation evaluation;
  const auto record = [&](EvaluatedImage::Kind kind, const std::string& name,
                          const DetectionResult& result, const std::optional<cv::Rect2d>& box,
                          const std::string& set = "") {
    EvaluatedImage image{kind, name, set, {}, {}};
    for (const Detection& d : result.detections) {
      image.scores.push_back(d.score);
      image.ious.push_back(box ? IntersectionOverUnion(d.box_full_px, *box) : 0.0);
    }
    evaluation.images.push_back(std::move(image));
  };
  {
    const int total = options.positive_renders + options.negative_renders;
    Progress progress("detector: evaluating on held-out renders", total);
    double total_ms = 0;
    for (int i = 0; i < total; ++i) {
      const bool with_drogue = i < options.positive_renders;
      const DetectorScene scene =
          RenderDetectorScene(options.scenes, with_drogue, true, options.seed, i);
      Timer timer;
      const DetectionResult result = detector.Detect(scene.left_gray_full);
      const double ms = timer.ElapsedMs();
      total_ms += ms;
      evaluation.max_detect_ms = std::max(evaluation.max_detect_ms, ms);
      record(with_drogue ? EvaluatedImage::Kind::kDrogueRender : EvaluatedImage::Kind::kEmptyRender,
             "render " + std::to_string(i), result, scene.box_full_px);
      progress.Update(i + 1);
    }
    evaluation.mean_detect_ms = total > 0 ? total_ms / total : 0;
  }
  for (const std::string& suite : options.suites) {
    std::vector<Scenario> scenarios;
    int total = 0;
    for (int k = 0; k < options.suite_seeds; ++k) {
      scenarios.push_back(MakeNamedScenario(suite, options.suite_seed + k));
      total += static_cast<int>(scenarios.back().frames.size());
    }
    Progress progress("detector: evaluating on " + suite, total);
    int done = 0;
    for (const Scenario& scenario : scenarios) {
      for (int i = 0; i < static_cast<int>(scenario.frames.size()); ++i) {
        const StereoFrame frame = RenderScenarioFrame(scenario, i);
        const bool with_drogue = scenario.frames[i].drogue_visible;
        record(with_drogue ? EvaluatedImage::Kind::kDrogueRender : EvaluatedImage::Kind::kEmptyRender,
               suite + " seed " + std::to_string(scenario.seed) + " frame " + std::to_string(i),
               detector.Detect(frame.left),
               with_drogue ? std::optional<cv::Rect2d>(frame.box_left_px) : std::nullopt, suite);
        progress.Update(++done);
      }
    }
  }
  if (!options.photo_dir.empty()) {
    std::vector<std::string> names;
    for (const auto& entry : std::filesystem::directory_iterator(options.photo_dir)) {
      const std::string ext = entry.path().extension().string();
      if (ext == ".jpg" || ext == ".png") names.push_back(entry.path().filename().string());
    }
    std::sort(names.begin(), names.end());
    const std::vector<std::string>& training = TrainingPhotos();
    Progress progress("detector: scanning photographs", static_cast<int>(names.size()));
    for (size_t i = 0; i < names.size(); ++i) {
      const cv::Mat photo = cv::imread(options.photo_dir + "/" + names[i], cv::IMREAD_GRAYSCALE);
      progress.Update(static_cast<int>(i) + 1);
      if (photo.empty()) continue;
      // A photo larger than a camera frame is first shrunk to fit one (chessboard.png is
      // 3595×3723), so that the enlarged image stays of a frame's order.
      constexpr double kFrameWidthPx = 1936, kFrameHeightPx = 1456;
      const double shrink =
          std::min({1.0, kFrameWidthPx / photo.cols, kFrameHeightPx / photo.rows});
      cv::Mat fitted = photo, enlarged;
      if (shrink < 1) cv::resize(photo, fitted, {}, shrink, shrink, cv::INTER_AREA);
      cv::resize(fitted, enlarged, {}, options.photo_scale, options.photo_scale,
                 cv::INTER_NEAREST);
      const bool in_training = std::find(training.begin(), training.end(), names[i]) !=
                               training.end();
      record(in_training ? EvaluatedImage::Kind::kTrainingPhoto
                         : EvaluatedImage::Kind::kHeldOutPhoto,
             names[i], detector.Detect(enlarged), std::nullopt);
    }
  }
  return evaluation;
}

DetectorMetrics MetricsAt(const DetectorEvaluation& evaluation, double score_threshold,
                          double min_iou, const std::string& set) {
  using Kind = EvaluatedImage::Kind;
  DetectorMetrics m;
  m.score_threshold = score_threshold;
  int best_matched = 0, empty_fp = 0, held_out_fp = 0, training_fp = 0;
  double iou_sum = 0;
  for (const EvaluatedImage& image : evaluation.images) {
    if (image.set != set) continue;
    int kept = 0;
    bool matched = false;
    for (size_t k = 0; k < image.scores.size(); ++k) {
      if (image.scores[k] < score_threshold) continue;
      ++kept;
      if (image.kind != Kind::kDrogueRender) continue;
      if (!matched && image.ious[k] >= min_iou) {
        matched = true;
        iou_sum += image.ious[k];
        best_matched += kept == 1;
      } else {
        ++m.false_positives;
      }
    }
    switch (image.kind) {
      case Kind::kDrogueRender:
        ++m.drogue_renders;
        m.true_positives += matched;
        break;
      case Kind::kEmptyRender:
        ++m.empty_renders;
        empty_fp += kept;
        break;
      case Kind::kHeldOutPhoto:
        ++m.held_out_photos;
        held_out_fp += kept;
        break;
      case Kind::kTrainingPhoto:
        ++m.training_photos;
        training_fp += kept;
        break;
    }
  }
  const auto ratio = [](double a, int b) { return b > 0 ? a / b : 0.0; };
  m.recall = ratio(m.true_positives, m.drogue_renders);
  m.precision = ratio(m.true_positives, m.true_positives + m.false_positives);
  m.best_detection_recall = ratio(best_matched, m.drogue_renders);
  m.mean_matched_iou = ratio(iou_sum, m.true_positives);
  m.empty_render_false_positives_per_image = ratio(empty_fp, m.empty_renders);
  m.held_out_photo_false_positives_per_image = ratio(held_out_fp, m.held_out_photos);
  m.training_photo_false_positives_per_image = ratio(training_fp, m.training_photos);
  return m;
}

}  // namespace drogue
