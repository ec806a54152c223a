// Training and evaluation of the boosted drogue detector (detector.h) on simulator renders.
//
// Training set (all seeded; `seed` changes every draw):
// - positives: renders of the drogue (sim/renderer.h, PaperRig, 1936×1456) at random poses:
//   distance min..max_distance_mm, lateral position anywhere the whole drogue stays inside
//   both images, yaw/pitch up to ±max_attitude_deg, any roll, random lighting, sensor blur,
//   noise and gain, drogue texture and a background from kTrainingBackgrounds (photos) or a
//   procedural texture. From each render's reduced left image, `jitters` crops of the
//   outline box with small random shifts and scale changes, each also mirrored;
// - negatives: renders without the drogue, windows of the positive renders away from the
//   drogue (IoU <= kNegativeIou: background and badly placed windows), and the opencv-doc
//   photographs of kTrainingPhotos scanned as reduced images; random windows first, then
//   `bootstrap_rounds` rounds of hard negatives (false detections of the current model).
// Held out for evaluation: other seeds (hence poses), the backgrounds of
// kHeldOutBackgrounds, and every opencv-doc photograph not in kTrainingPhotos.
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

// Backgrounds (file names in the opencv-doc sample directory) of training and of held-out
// renders, and the photographs used as training negatives.
const std::vector<std::string>& TrainingBackgrounds();
const std::vector<std::string>& HeldOutBackgrounds();
const std::vector<std::string>& TrainingPhotos();

struct SceneOptions {
  double min_distance_mm = 1500;      // rim center distance range, mm
  double max_distance_mm = 4000;
  double max_attitude_deg = 15;       // yaw and pitch range, ± degrees
  int supersampling = 2;              // renderer rays per pixel side in the drogue's box

  void Check() const;
};

// One rendered left image (8-bit gray, full resolution) and the drogue's outline box.
struct DetectorScene {
  cv::Mat left_gray_full;
  std::optional<cv::Rect2d> box_full_px;  // none without the drogue
};

// Scene `index` of the stream keyed by (seed, held_out): held-out scenes draw backgrounds
// from HeldOutBackgrounds() and other procedural seeds. Deterministic.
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
  SceneOptions scenes;
  int positive_renders = 160;         // renders with the drogue, count
  int negative_renders = 24;          // renders without the drogue, count
  int jitters = 3;                    // crops per positive render (each also mirrored)
  double jitter_shift = 0.05;         // largest crop center shift, fraction of box side
  double jitter_scale = 0.1;          // largest crop size change, fraction (the scan's
                                      // pyramid step is 19%)
  int random_negatives_per_image = 150;  // random negative windows per image, count
  int bootstrap_rounds = 2;           // hard-negative mining rounds, count
  int hard_negatives_per_round = 6000;   // most hard negatives added per round, count
  BoostTrainingOptions boost;
  DetectorOptions scan;               // the scan of hard-negative mining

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

  void Check() const;
};

struct PhotoFalsePositives {
  std::string name;
  bool used_in_training = false;
  int false_positives = 0;
};

struct DetectorEvaluation {
  int positive_renders = 0;
  int true_positives = 0;             // renders whose drogue a detection matched
  int false_positives = 0;            // unmatched detections on positive renders
  double recall = 0;                  // true_positives / positive_renders
  double precision = 0;               // TP / (TP + FP), over the positive renders
  double best_detection_recall = 0;   // renders whose best-scored detection matched
  double mean_matched_iou = 0;
  int negative_renders = 0;
  int negative_render_false_positives = 0;
  std::vector<PhotoFalsePositives> photos;
  double mean_detect_ms = 0;          // Detect() on 1936×1456 left images
  double max_detect_ms = 0;
};

// Runs `detector` on held-out renders and on every photograph (*.jpg, *.png) of photo_dir
// (none contains a drogue: every detection there is a false positive). Progress on stderr.
DetectorEvaluation EvaluateDetector(const DetectorEvaluationOptions& options,
                                    const Detector& detector);

}  // namespace drogue
