// The drogue detector of stage 1 (paper, section 2.1): a boosted (AdaBoost-family)
// classifier over a sliding window, run when the tracker has no target.
//
// Why this detector. The paper only says "Adaboost". OpenCV offers two boosted detectors:
// xobjdetect's WBDetector (WaldBoost on aggregated channel features) and cv::ml::Boost as a
// plain classifier. WBDetector trains from directories of fixed 24×24 crops and negative
// images, fixes its own window scan and thresholds, and gives no control over the pyramid,
// determinism or the speed of training. We build the same kind of detector from parts we
// control: aggregated channel features (channel_features.h, the features WaldBoost uses),
// Real AdaBoost with depth-2 trees turned into a soft cascade (boosted_model.h), and our
// own scan: a pyramid of the reduced image in which a square
// window slides with a stride of `stride_px`; its central kObjectPx square is the drogue's
// outline box (the drogue seen roughly frontally is a circle, so a square window over the
// rim fits). Windows scoring >= score_threshold that have min_neighbors neighbours
// (WithNeighbors) are kept, then non-maximum suppression.
//
// Image sizes (eq. 1, track/resize.h): the detector runs on the left image reduced by
// resize_scale, averaged over resize_scale² blocks; with no box known yet the processed
// region is the whole image, whose width (1936 px) gives 4. Boxes come back in full-
// resolution pixels (cv::Rect2d, x/y = left/top edge indices).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "drogue/detect/boosted_model.h"

namespace drogue {

struct DetectorOptions {
  // The trained model; "" = the committed one (DefaultDetectorModelPath()).
  std::string model_path;
  int resize_scale = 4;          // reduction of the image before the scan (eq. 1), factor
  // Smallest outline box side searched, full px: ≈ 4.7 m, one pyramid level beyond the 1-4 m
  // working range (a drogue at 4 m is ≈ 168 px).
  double min_box_px = 142.7;
  double max_box_px = 900;       // largest outline box side searched, full px (≈ 0.75 m)
  double scale_step = 1.1892;    // size ratio of consecutive pyramid levels (2^(1/4))
  int stride_px = 2;             // window step, pyramid-level px
  // Around every window of the boosting decision (score >= 0) the scan also tries, at a 1 px
  // step, the windows less than stride_px away: a drogue's best window and the neighbours
  // min_neighbors asks for, at a small part of the cost of a 1 px step everywhere.
  bool refine = true;
  // Boosted score a window needs (0 = the boosting decision). Chosen on validation renders
  // of the committed model, held out from training and from the evaluation: below the score
  // of nearly every drogue there (the rare lower one is a weak candidate of stage_one.h),
  // above nearly every false detection (`drogue train-detector --evaluate-only --eval-seed
  // 2000003 --eval-positives 50 --thresholds 10,20,30` gives the recall and false positives
  // at each threshold).
  double score_threshold = 20;
  // Neighbours a kept window needs (WithNeighbors; the minNeighbors of OpenCV's
  // CascadeClassifier, after Viola and Jones): a drogue scores over neighbouring positions
  // and sizes of the window, as training jitters its box, while a pattern training never saw
  // can score high in a window or two alone. Chosen with score_threshold on the same
  // validation renders (0 = every window counts).
  int min_neighbors = 4;
  double nms_iou = 0.3;          // a box overlapping a better one above this IoU is dropped
  int max_detections = 10;       // detections returned at most, count

  void Check() const;
};

struct Detection {
  cv::Rect2d box_full_px;        // the drogue's outline box, square
  double score = 0;              // boosted score (higher is more drogue-like)
};

struct DetectionResult {
  bool success = false;          // some window passed score_threshold
  std::string message;
  std::vector<Detection> detections;  // after NMS, best first
  int windows_scanned = 0;
};

class Detector {
 public:
  virtual ~Detector() = default;
  // Detects drogues in the left gray (CV_8UC1) full-resolution image. Throws InputError for
  // an empty or non-gray image.
  virtual DetectionResult Detect(const cv::Mat& left_gray_full) const = 0;
};

// The boosted detector with `options.model_path` (or the committed model). Throws
// InputError for bad options or an unreadable model.
std::unique_ptr<Detector> CreateDetector(const DetectorOptions& options);

// The committed model, detector/drogue_boost.yaml.gz: the installed copy (P/share/drogue for
// a program in P/bin, as `cmake --install` lays them out) when there is one, else the
// source tree's data/.
std::string DefaultDetectorModelPath();

// The pyramid ScanImage scans: the reduced gray image resampled so that the object side
// kObjectPx covers every size from min_box_px to max_box_px in steps of scale_step, each
// level bordered by the window's margin (replicated); fx, fy: gray px per level px.
struct ScanLevel {
  cv::Mat image;
  double fx = 1, fy = 1;
};
std::vector<ScanLevel> MakeScanPyramid(const DetectorOptions& options, const cv::Mat& gray);

// Every window of the (already reduced) gray image that passes score_threshold, those of
// the stride and (refine) those around the stride's windows of score >= 0; boxes in that
// image's pixels, before NMS and the neighbours' test; `windows_scanned` counts the windows
// tried. Used by the detector and by training to mine hard negatives.
std::vector<Detection> ScanImage(const BoostedModel& model, const DetectorOptions& options,
                                 const cv::Mat& gray, int* windows_scanned = nullptr);

// A window's neighbours are the other windows of the boosting decision (score >= 0) that
// overlap it at IoU > kNeighborIou.
constexpr double kNeighborIou = 0.5;

// The windows scoring >= score_threshold that have at least min_neighbors neighbours among
// `windows` (a scan down to score 0 or lower), in their order.
std::vector<Detection> WithNeighbors(const std::vector<Detection>& windows,
                                     double score_threshold, int min_neighbors);

// Greedy non-maximum suppression: sorts by score and drops boxes whose IoU with a kept one
// exceeds iou; at most max_count boxes.
std::vector<Detection> SuppressNonMaxima(std::vector<Detection> detections, double iou,
                                         int max_count);

double IntersectionOverUnion(const cv::Rect2d& a, const cv::Rect2d& b);

}  // namespace drogue
