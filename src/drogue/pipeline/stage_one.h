// Stage 1 of the paper (section 2.1) in the per-frame loop: detect the drogue when not
// tracking, track it with KCF otherwise; stages 2-3 verify every box (pipeline/sequence.h).
//
// Beyond the paper, detection is verified rather than trusted: the detector's windows are
// candidates, best first, and the sequence runner runs stages 2-3 on up to max_candidates of
// them until one holds the drogue. A strong candidate (boosted score >= the detector's
// score_threshold) counts when stages 2-3 succeed; a weak one (weak_score_threshold <= score
// < score_threshold, a drogue the detector is unsure of: far, blurred, unusual light) only
// when they succeed with confidence >= weak_min_confidence. The verified box starts the
// tracker; after each frame the drogue's outline measured by stages 2-3 (where the method
// measures it) corrects the tracker's box, so that the box follows the drogue's scale.
// A frame with no verified drogue is "lost", never a guess.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "drogue/detect/detector.h"
#include "drogue/track/tracker.h"

namespace drogue {

struct StageOneOptions {
  DetectorOptions detector;          // its score_threshold makes a candidate strong
  TrackerOptions tracker;
  // Chosen on the committed model's validation renders (detect/detector.h): drogues scored
  // >= 34.4 there, the hard suite's farthest ones down to 13; false windows reach 31.5, so
  // weak candidates need the confirmation below.
  double weak_score_threshold = 8;   // lowest boosted score of a candidate
  double weak_min_confidence = 0.6;  // stages 2-3 confidence a weak candidate needs, [0, 1]
  int max_candidates = 3;            // candidates verified per frame at most, count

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

class StageOne {
 public:
  // Throws InputError naming the field for bad options, or for an unreadable model.
  explicit StageOne(const StageOneOptions& options);

  bool tracking() const { return tracker_.tracking(); }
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
  // Stages 2-3 did not find the drogue in the tracked box: stop tracking.
  void Lost() { tracker_.MarkLost(); }

 private:
  StageOneOptions options_;
  std::unique_ptr<Detector> detector_;
  DrogueTracker tracker_;
};

}  // namespace drogue
