// Stage 1 of the paper (section 2.1) in the per-frame loop: detect the drogue when not
// tracking, track it with KCF otherwise; stages 2-3 verify every box.
//
// Beyond the paper, detection is verified rather than trusted: the detector's windows are
// candidates, best first, and stages 2-3 run on up to max_candidates of them until one
// holds the drogue. A strong candidate (boosted score >= the detector's score_threshold)
// counts when stages 2-3 succeed; a weak one (weak_score_threshold <= score <
// score_threshold, a drogue the detector is unsure of: far, blurred, unusual light) only
// when they succeed with confidence >= weak_min_confidence, since false windows also score
// in that range. The verified box starts the tracker; after each frame the drogue's
// outline measured by stages 2-3 (where the method measures it) corrects the tracker's
// box, so that the box follows the drogue's scale. A frame with no verified drogue is
// "lost", never a guess.
//
// Tracking by measurement (track/motion_predictor.h): once the method has measured the
// drogue's outline, the boxes, center points and depths of the last two frames predict this
// frame's box, center and depth hint. Stages 2-3 run on the predicted box first, expanded
// (SearchBox) so that an outline the ROI once cut is not measured cut again; when they
// find the drogue where predicted and measure its outline at the predicted size, KCF does
// not run: the tracker takes the measured outline box (DrogueTracker::Follow). Otherwise
// the frame goes the KCF way as before (the predicted attempt is timed as "retry"): the
// tracked box, then detection, each tried again grown when it cuts the outline
// (LocateMeasuringOutline). (Without the outline the box cannot follow the drogue: the
// hole's image moves against the outline's as the attitude changes.) Methods that measure
// no outline (box, ellipse, the paper family) never predict.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "drogue/dataset/dataset.h"
#include "drogue/detect/detector.h"
#include "drogue/pipeline/box_source.h"
#include "drogue/pipeline/locator.h"
#include "drogue/track/motion_predictor.h"
#include "drogue/track/resize.h"
#include "drogue/track/tracker.h"

namespace drogue {

struct StageOneOptions {
  DetectorOptions detector;          // its score_threshold makes a candidate strong
  TrackerOptions tracker;
  bool predict = true;               // tracking by measurement (see above)
  MotionPredictorOptions prediction;
  double weak_score_threshold = 8;   // lowest boosted score of a candidate
  double weak_min_confidence = 0.6;  // stages 2-3 confidence a weak candidate needs, [0, 1]
  int max_candidates = 3;            // candidates verified per frame at most, count
  // When stages 2-3 find the drogue in a tracked or detected box but do not measure its
  // outline (with a method that measures one), they run once more on that box grown by this
  // about its center, and that attempt is taken if it measures the outline, ratio: KCF's and
  // the detector's boxes can be 10% or more smaller than the drogue, and without the
  // outline there is neither its axis nor tracking by measurement. 1 = never.
  double outline_retry_growth = 1.15;

  void Check() const;
};

struct Candidate {
  cv::Rect2d box_full_px;   // the drogue's outline box, raw left pixels (inside the image)
  double score = 0;         // boosted score
  bool weak = false;        // below the detector's score_threshold
};

struct TrackStep {
  std::optional<cv::Rect2d> box_full_px;  // absent when not tracking or the tracker failed
  std::string message;                    // why it failed
  double ms = 0;
};

struct DetectStep {
  std::vector<Candidate> candidates;      // best first, at most max_candidates
  std::string message;                    // why there is none
  double ms = 0;
};

// Stage 1 of a stream of frames; a new one is not tracking, so its first Locate detects.
class StageOne : public BoxSource {
 public:
  // Throws InputError naming the field for bad options, or for an unreadable model.
  explicit StageOne(const StageOneOptions& options);

  // The frame's drogue: the predicted box first (with the predicted depth and outline box as
  // the hint), then the tracked box, with the last frame's center depth as the hint that
  // narrows the right ROI (LocateOptions::depth_hint_tolerance); when stages 2-3 find no
  // drogue in it, or nothing is tracked, the detector's candidates in turn (no hint) until
  // one is verified. Attempts of stages 2-3 other than the one returned are timed as "retry".
  LocatedFrame Locate(const Locator& locator, const Dataset::Frame& frame) override;

  // The parts of Locate.
  bool tracking() const { return tracker_.tracking(); }
  // This frame's box and depth hint predicted from the last frames' measurements; none when
  // not tracking, without measurements, with prediction off, or when less of the box than
  // the tracker's min_inside_fraction is inside an image of `image_size`.
  std::optional<MotionPrediction> Predict(cv::Size image_size) const;
  // The box stages 2-3 search for the predicted drogue: the predicted outline box expanded by
  // the paper's compensation (section 3.2; the Locator adds its own on top), and at least
  // the size of the last box the detector found (a KCF box may be cut too), scaled to the
  // predicted depth, about the predicted box's center; clipped to an image of `image_size`.
  // A measured outline box is the rim's image only where the ROI leaves room around it: in a
  // ROI cut to the outline, the outline fit takes an inner edge (the rim ring's), and a box
  // that follows it would stay cut.
  cv::Rect2d SearchBox(const MotionPrediction& prediction, const CompensationOptions& compensation,
                       cv::Size image_size) const;
  // Whether stages 2-3's result on the predicted box confirms the prediction: the drogue
  // found where predicted, its outline measured at the predicted size.
  bool Confirms(const MotionPrediction& prediction, const LocateResult& located) const;
  // Tracks the drogue into this frame (8-bit gray, full resolution); no box when not tracking.
  TrackStep Track(const cv::Mat& left_gray_full);
  // The detector's candidates in this frame.
  DetectStep Detect(const cv::Mat& left_gray_full) const;
  // Whether stages 2-3, with this success and confidence, verify the candidate.
  bool Verifies(const Candidate& candidate, bool success, double confidence) const;
  // Stages 2-3 found the drogue in `box_full_px` of this frame: starts tracking it if not
  // tracking, and corrects the tracked box with the measured outline box when there is one.
  // Returns a note when the tracker could not take the box ("" otherwise).
  std::string Found(const cv::Mat& left_gray_full, const cv::Rect2d& box_full_px,
                    const std::optional<cv::Rect2d>& measured_outline_px);
  // Stages 2-3 on a tracked or detected `box_full_px` with the hint, and once more on it
  // grown by outline_retry_growth when they find the drogue without its outline; the
  // attempt not returned is added to `retry_ms`.
  LocateResult LocateMeasuringOutline(const Locator& locator, const Dataset::Frame& frame,
                                      const cv::Rect2d& box_full_px, const LocateHint& hint,
                                      double& retry_ms) const;
  // Stages 2-3 did not find the drogue in the tracked box: stop tracking.
  void Lost() { tracker_.MarkLost(); }

 private:
  StageOneOptions options_;
  std::unique_ptr<Detector> detector_;
  DrogueTracker tracker_;
  MotionPredictor predictor_;
  std::optional<double> depth_hint_mm_;  // the last frame's center depth, while it is found
  // The last box that detection gave and stages 2-3 verified, and the drogue's
  // center depth in that frame (SearchBox).
  struct FoundBox {
    cv::Size2d size_px;
    double depth_mm = 0;
  };
  std::optional<FoundBox> found_box_;
};

}  // namespace drogue
