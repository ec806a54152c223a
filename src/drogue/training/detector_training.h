// Training and evaluation of the boosted drogue detector (detector.h) on simulator renders.
//
// Training set (all seeded; `seed` changes every draw):
// - positives: renders of the drogue (sim/renderer.h, PaperRig, 1936×1456) at random poses:
//   distance min..max_distance_mm, lateral position anywhere the whole drogue stays inside
//   both images, yaw/pitch up to ±max_attitude_deg, any roll, random lighting, sensor blur,
//   noise and gain, drogue texture and a background from TrainingPhotos() or a procedural
//   texture; a fraction `appearance_fraction` of the renders (and of the renders without the
//   drogue) instead draws the appearance of the `realistic` scenario (sim/scenario_library.h:
//   a randomized drogue, the sun behind or ahead, a sky with clouds and the tanker's
//   underside, or a photo; gains, vignetting, motion and defocus blur, JPEG), its photos
//   replaced by those above. From each render's reduced left image, `jitters` crops of the
//   outline box with small random shifts and scale changes, each also mirrored;
// - negatives: renders without the drogue, windows of the positive renders away from the
//   drogue (IoU <= kNegativeIou: background and badly placed windows), and the opencv-doc
//   photographs of TrainingPhotos() scanned as reduced images at their size and enlarged
//   twice; random windows first, then
//   `bootstrap_rounds` rounds of hard negatives (false detections of the current model).
// Held out for evaluation: other seeds (hence poses), the backgrounds of
// HeldOutBackgrounds(), and every opencv-doc photograph not in TrainingPhotos().
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "drogue/detect/boosted_model.h"
#include "drogue/detect/detector.h"

namespace drogue {

constexpr double kNegativeIou = 0.3;   // windows overlapping the drogue less are negatives

// File names in the opencv-doc sample directory: the photographs of training (render
// backgrounds and negatives) and the backgrounds of held-out renders (disjoint).
const std::vector<std::string>& TrainingPhotos();
const std::vector<std::string>& HeldOutBackgrounds();

struct SceneOptions {
  double min_distance_mm = 1500;      // rim center distance range, mm
  double max_distance_mm = 4000;
  double max_attitude_deg = 15;       // yaw and pitch range, ± degrees
  int supersampling = 2;              // renderer rays per pixel side in the drogue's box
  double appearance_fraction = 0;     // scenes with the randomized appearance, fraction

  void Check() const;
};

// One rendered left image (8-bit gray, full resolution) and the drogue's outline box.
struct DetectorScene {
  cv::Mat left_gray_full;
  std::optional<cv::Rect2d> box_full_px;  // none without the drogue
};

// Scene `index` of the stream keyed by (seed, held_out): training scenes draw photo
// backgrounds from TrainingPhotos(), held-out ones from HeldOutBackgrounds(), both sometimes
// a procedural texture (of other seeds); randomized-appearance scenes also a sky.
// Deterministic.
DetectorScene RenderDetectorScene(const SceneOptions& options, bool with_drogue, bool held_out,
                                  std::uint64_t seed, int index);

// The features of the window whose object box is the square of side `object_side_px`
// centered at `center_px` in `gray` (resampled so that the side becomes kObjectPx, as the
// detector's pyramid does; mirrored left-right if `mirror`). Out-of-image parts replicate
// the border.
void CropWindowFeatures(const cv::Mat& gray, cv::Point2d center_px, double object_side_px,
                        bool mirror, float* features);

struct DetectorTrainingOptions {
  std::uint64_t seed = 1;             // seed of every random draw
  // Distances 1.5-4 m, attitude +-15 deg, supersampling 2, half the renders with the
  // randomized appearance. The defaults are the committed model's training set.
  SceneOptions scenes{1500, 4000, 15, 2, 0.5};
  int positive_renders = 400;         // renders with the drogue, count
  int negative_renders = 40;          // renders without the drogue, count
  int jitters = 3;                    // crops per positive render (each also mirrored)
  double jitter_shift = 0.05;         // largest crop center shift, fraction of box side
  double jitter_scale = 0.1;          // largest crop size change, fraction (the scan's
                                      // pyramid step is 19%)
  std::vector<double> photo_scales = {1, 2};  // sizes at which TrainingPhotos() are
                                             // negatives (empty: none), factor
  int random_negatives_per_image = 150;  // random negative windows per image, count
  int bootstrap_rounds = 3;           // hard-negative mining rounds, count
  int hard_negatives_per_round = 6000;   // most hard negatives added per round, count
  BoostTrainingOptions boost{400};    // 400 trees (of depth 2)
  // The scan of hard-negative mining (its model_path, score_threshold and min_neighbors are
  // not used), without the refinement: the committed model was mined at the stride alone.
  DetectorOptions scan = [] {
    DetectorOptions coarse;
    coarse.refine = false;
    return coarse;
  }();
  double mining_threshold = 0;        // false detections scoring above are hard negatives

  void Check() const;
};

struct DetectorTrainingReport {
  int positives = 0;                  // positive samples (with mirrors)
  int negatives = 0;                  // negative samples at the end
  std::vector<int> hard_negatives;    // added per bootstrap round
  double render_seconds = 0;
  double train_seconds = 0;
};

// Renders the training set and trains the model. Progress goes to stderr.
BoostedModel TrainDetector(const DetectorTrainingOptions& options,
                           DetectorTrainingReport* report = nullptr);

struct DetectorEvaluationOptions {
  std::uint64_t seed = 1000003;       // seed of the held-out scenes (not a training seed)
  SceneOptions scenes;
  int positive_renders = 40;          // held-out renders with the drogue, count
  int negative_renders = 10;          // held-out renders without the drogue, count
  double min_iou = 0.5;               // a detection matches the drogue from this IoU
  std::string photo_dir;              // photographs scanned for false positives; "" = none
  int photo_scale = 4;                // photos are enlarged by this (nearest) before Detect,
                                      // so that at resize_scale 4 the detector scans the
                                      // photo's own pixels, factor
  // Named scenarios (sim/scenario_library.h) whose every frame is also evaluated, each
  // reported apart: rendered with the seeds suite_seed .. suite_seed + suite_seeds - 1 (no
  // training draws a named scenario).
  std::vector<std::string> suites = {"realistic", "hard"};
  std::uint64_t suite_seed = 1000003;
  int suite_seeds = 1;                // seeds per suite, count

  void Check() const;
};

// What the detector returned on one evaluation image.
struct EvaluatedImage {
  enum class Kind { kDrogueRender, kEmptyRender, kHeldOutPhoto, kTrainingPhoto };
  Kind kind = Kind::kDrogueRender;
  std::string name;                   // photo file name, "render N", or "SUITE seed S frame N"
  std::string set;                    // the suite of a suite frame, else ""
  std::vector<double> scores;         // of the detections, best first
  std::vector<double> ious;           // IoU of each with the drogue's box (0 without one)
};

struct DetectorEvaluation {
  std::vector<EvaluatedImage> images;
  double mean_detect_ms = 0;          // Detect() on the 1936×1456 renders
  double max_detect_ms = 0;
};

// Runs `detector` on held-out renders, on the suites' frames and on every photograph (*.jpg,
// *.png) of photo_dir (none contains a drogue: every detection there is a false positive).
// Progress on stderr.
DetectorEvaluation EvaluateDetector(const DetectorEvaluationOptions& options,
                                    const Detector& detector);

// The figures of an evaluation's images of `set` ("": the held-out scenes and the photos,
// else a suite) for detections scoring >= score_threshold (at or above the detector's own
// threshold). A drogue render is a true positive when a detection has
// IoU >= min_iou with its box (the first such detection); every other detection is a false
// positive.
struct DetectorMetrics {
  double score_threshold = 0;
  int drogue_renders = 0;
  int true_positives = 0;
  int false_positives = 0;            // on drogue renders
  double recall = 0;                  // true_positives / drogue_renders
  double precision = 0;               // TP / (TP + FP) on drogue renders
  double best_detection_recall = 0;   // drogue renders whose best detection matched
  double mean_matched_iou = 0;
  int empty_renders = 0;
  double empty_render_false_positives_per_image = 0;
  int held_out_photos = 0;
  double held_out_photo_false_positives_per_image = 0;
  int training_photos = 0;
  double training_photo_false_positives_per_image = 0;
};
DetectorMetrics MetricsAt(const DetectorEvaluation& evaluation, double score_threshold,
                          double min_iou, const std::string& set = "");

}  // namespace drogue
