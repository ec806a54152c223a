// Stage 1 of the paper (section 2.1): KCF tracking of the drogue on the reduced left image
// (eq. 1, track/resize.h), with the failure checks and the scale following that KCF lacks.
//
// cv::TrackerKCF keeps the size of its initial box and reports failure only when its
// correlation peak falls below `detect_thresh`, which it does not do reliably (it happily
// locks onto background). DrogueTracker therefore
// - runs KCF on the image reduced by resize_scale (eq. 1 on the box width, or fixed);
// - after each KCF update, rejects the box when KCF reports failure, when the box center
//   jumped by more than max_motion_fraction of the box side, when too little of the box is
//   inside the image, or when the patch under the box no longer looks like the drogue: its
//   normalized cross-correlation with the template taken at the last Init/Correct is below
//   min_confidence (this is what catches a vanished target);
// - accepts, after each frame, the drogue's box measured by the later stages (Correct):
//   it refreshes the template, and re-initializes KCF on the measured box when its size
//   changed by more than reinit_size_change or its center moved by more than
//   reinit_center_px (or eq. 1 now gives another scale), so that the box follows scale;
// - accepts a box measured without an Update (Follow, tracking by measurement,
//   track/motion_predictor.h): KCF is re-initialized on it, in its frame, only when the next
//   Update runs, so that frames the prediction covers cost no KCF at all;
// - MarkLost() lets the caller stop tracking (then detect again and Init).
// All boxes are in full-resolution pixels (cv::Rect2d, x/y = left/top edge indices).
#pragma once

#include <memory>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/tracking.hpp>

namespace drogue {

struct TrackerOptions {
  // KCF parameters (cv::TrackerKCF::Params; OpenCV's defaults). Features are gray values:
  // the frames are gray, so KCF's color-names features do not apply.
  double detect_thresh = 0.5;           // KCF peak response below which KCF fails, in [0, 1]
  double sigma = 0.2;                   // Gaussian kernel bandwidth, unitless
  double lambda = 0.01;                 // ridge regularization, unitless
  double interp_factor = 0.075;         // model adaptation rate per frame, in [0, 1]
  double output_sigma_factor = 1.0 / 16;  // target response width, fraction of box side
  int max_patch_area_px = 80 * 80;      // KCF halves its search patch above this, reduced px²
  // Resize scale of the tracked image: 0 = eq. 1 on the box width, else that fixed scale.
  int resize_scale = 0;
  // Failure checks of Update and limits of Init/Correct.
  double min_box_side_px = 16;          // smallest accepted box side, full px
  double max_box_fraction = 0.9;        // largest box side, fraction of the image side
  double max_motion_fraction = 0.5;     // largest center jump per frame, fraction of box side
  double min_inside_fraction = 0.5;     // smallest box area fraction inside the image
  double min_confidence = 0.3;          // smallest NCC of box patch vs template, in [-1, 1]
  // Correct(): re-initialize KCF when the measured box differs this much.
  double reinit_size_change = 0.1;      // relative change of width or height
  double reinit_center_px = 4;          // center displacement, full px
  double max_size_change = 0.5;         // measured boxes changing size more are rejected, relative

  void Check() const;
};

struct TrackResult {
  bool success = false;
  std::string message;
  cv::Rect2d box_full_px;   // the tracked box (valid when success)
  bool kcf_success = false; // what KCF itself reported (peak >= detect_thresh)
  double confidence = 0;    // NCC of the patch under the box with the template, in [-1, 1]
  int resize_scale = 0;     // scale of the image KCF ran on
};

struct CorrectResult {
  bool accepted = false;       // the measurement was taken (else the tracker is unchanged)
  bool reinitialized = false;  // KCF was re-initialized on the measured box
  std::string message;
};

class DrogueTracker {
 public:
  // Throws InputError naming the field for bad options.
  explicit DrogueTracker(const TrackerOptions& options);

  // Starts tracking `box_full_px` in the left gray (CV_8UC1) full-resolution image. Throws
  // InputError for a bad image or a box that is empty, too small, too large or not inside
  // the image.
  void Init(const cv::Mat& left_gray_full, const cv::Rect2d& box_full_px);

  // Tracks into the next frame. success=false (and the tracker is lost) when it was not
  // tracking or a failure check failed; the message says which.
  TrackResult Update(const cv::Mat& left_gray_full);

  // Feeds the drogue's box measured in the frame of the last Init/Update (see above).
  // Rejected (accepted=false) when not tracking, or the box is too small, too large, not
  // inside the image, or changed size by more than max_size_change.
  CorrectResult Correct(const cv::Rect2d& measured_box_full_px);

  // The drogue's box measured in this frame without an Update: the box and this frame (reduced)
  // replace the tracker's; KCF restarts on them at the next Update. Rejected, the tracker
  // unchanged, when not tracking or the box is too small, too large or not inside the image.
  CorrectResult Follow(const cv::Mat& left_gray_full, const cv::Rect2d& measured_box_full_px);

  // Stops tracking; Update fails until the next Init.
  void MarkLost() { tracking_ = false; }

  bool tracking() const { return tracking_; }
  const cv::Rect2d& box_full_px() const { return box_full_px_; }
  int resize_scale() const { return resize_scale_; }

 private:
  // Why the box is not acceptable for Init/Correct in the current image, or "" if it is.
  std::string BoxProblem(const cv::Rect2d& box_full_px) const;
  // The resize scale KCF runs at for a box: fixed, or eq. 1 on its width.
  int ScaleFor(const cv::Rect2d& box_full_px) const;
  // (Re)starts KCF and the template on box_full_px_ in last_reduced_ (reduced again from
  // last_full_ when the scale changes).
  void Restart();
  // The patch of last_reduced_ under `box_full_px`, resized to the template size.
  cv::Mat Patch(const cv::Rect2d& box_full_px) const;

  TrackerOptions options_;
  cv::Ptr<cv::TrackerKCF> kcf_;
  bool tracking_ = false;
  bool kcf_stale_ = false;      // Follow moved the box: KCF restarts at the next Update
  cv::Size image_size_;
  int resize_scale_ = 0;
  cv::Mat last_full_;           // copy of the last Init/Update frame, for a re-initialization
  cv::Mat last_reduced_;        // the last frame reduced by resize_scale_
  cv::Rect2d box_full_px_;
  cv::Rect kcf_box_reduced_px_; // KCF's own (integer) box at the last step
  cv::Mat template_;            // patch under the box at the last Init/Correct
};

}  // namespace drogue
