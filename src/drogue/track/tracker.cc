#include "drogue/track/tracker.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "drogue/util/image.h"
#include "drogue/track/resize.h"
#include "drogue/util/error.h"

namespace drogue {
namespace {

constexpr int kTemplateSidePx = 32;  // side of the NCC template, px

cv::Point2d Center(const cv::Rect2d& box) {
  return {box.x + box.width / 2, box.y + box.height / 2};
}

double InsideFraction(const cv::Rect2d& box, cv::Size image_size) {
  const cv::Rect2d inside = box & cv::Rect2d(0, 0, image_size.width, image_size.height);
  return inside.area() / box.area();
}

// Normalized cross-correlation of two same-size float patches; 0 when either is flat
// (a vanished target leaves a flat patch).
double Ncc(const cv::Mat& a, const cv::Mat& b) {
  cv::Scalar mean_a, std_a, mean_b, std_b;
  cv::meanStdDev(a, mean_a, std_a);
  cv::meanStdDev(b, mean_b, std_b);
  constexpr double kFlatStd = 1.0;  // gray levels
  if (std_a[0] < kFlatStd || std_b[0] < kFlatStd) return 0;
  const cv::Mat da = a - mean_a[0];
  const cv::Mat db = b - mean_b[0];
  return da.dot(db) / (a.total() * std_a[0] * std_b[0]);
}

}  // namespace

void TrackerOptions::Check() const {
  CheckInput(detect_thresh >= 0 && detect_thresh <= 1,
             "TrackerOptions.detect_thresh must be in [0, 1]");
  CheckInput(sigma > 0, "TrackerOptions.sigma must be > 0");
  CheckInput(lambda > 0, "TrackerOptions.lambda must be > 0");
  CheckInput(interp_factor >= 0 && interp_factor <= 1,
             "TrackerOptions.interp_factor must be in [0, 1]");
  CheckInput(output_sigma_factor > 0, "TrackerOptions.output_sigma_factor must be > 0");
  CheckInput(max_patch_area_px >= 16, "TrackerOptions.max_patch_area_px must be >= 16");
  CheckInput(resize_scale >= 0, "TrackerOptions.resize_scale must be >= 0 (0 = eq. 1)");
  CheckInput(min_box_side_px >= 4, "TrackerOptions.min_box_side_px must be >= 4");
  CheckInput(max_box_fraction > 0 && max_box_fraction <= 1,
             "TrackerOptions.max_box_fraction must be in (0, 1]");
  CheckInput(max_motion_fraction > 0, "TrackerOptions.max_motion_fraction must be > 0");
  CheckInput(min_inside_fraction > 0 && min_inside_fraction <= 1,
             "TrackerOptions.min_inside_fraction must be in (0, 1]");
  CheckInput(min_confidence >= -1 && min_confidence <= 1,
             "TrackerOptions.min_confidence must be in [-1, 1]");
  CheckInput(reinit_size_change >= 0, "TrackerOptions.reinit_size_change must be >= 0");
  CheckInput(reinit_center_px >= 0, "TrackerOptions.reinit_center_px must be >= 0");
  CheckInput(max_size_change > 0, "TrackerOptions.max_size_change must be > 0");
}

DrogueTracker::DrogueTracker(const TrackerOptions& options) : options_(options) {
  options_.Check();
}

std::string DrogueTracker::BoxProblem(const cv::Rect2d& box) const {
  if (!(box.width >= options_.min_box_side_px && box.height >= options_.min_box_side_px)) {
    return "box smaller than min_box_side_px";
  }
  if (box.width > options_.max_box_fraction * image_size_.width ||
      box.height > options_.max_box_fraction * image_size_.height) {
    return "box larger than max_box_fraction of the image";
  }
  if (InsideFraction(box, image_size_) < options_.min_inside_fraction) {
    return "box not inside the image";
  }
  return "";
}

cv::Mat DrogueTracker::Patch(const cv::Rect2d& box_full_px) const {
  const cv::Rect2d box = ToReducedPx(box_full_px, resize_scale_) &
                         cv::Rect2d(0, 0, last_reduced_.cols, last_reduced_.rows);
  cv::Mat patch;
  cv::resize(last_reduced_(cv::Rect(box)), patch, {kTemplateSidePx, kTemplateSidePx}, 0, 0,
             cv::INTER_AREA);
  patch.convertTo(patch, CV_32F);
  return patch;
}

int DrogueTracker::ScaleFor(const cv::Rect2d& box_full_px) const {
  return options_.resize_scale > 0 ? options_.resize_scale : ResizeScale(box_full_px.width);
}

void DrogueTracker::Restart() {
  const int scale = ScaleFor(box_full_px_);
  if (scale != resize_scale_ || last_reduced_.empty()) {
    resize_scale_ = scale;
    last_reduced_ = ReduceImage(last_full_, resize_scale_);
  }
  cv::TrackerKCF::Params params;
  params.detect_thresh = static_cast<float>(options_.detect_thresh);
  params.sigma = static_cast<float>(options_.sigma);
  params.lambda = static_cast<float>(options_.lambda);
  params.interp_factor = static_cast<float>(options_.interp_factor);
  params.output_sigma_factor = static_cast<float>(options_.output_sigma_factor);
  params.max_patch_size = options_.max_patch_area_px;
  // OpenCV's KCF needs a compressed and a non-compressed descriptor; on gray frames both
  // are the gray values (color names need color), compressed to their single channel.
  params.desc_pca = cv::TrackerKCF::GRAY;
  params.desc_npca = cv::TrackerKCF::GRAY;
  params.compressed_size = 1;
  kcf_ = cv::TrackerKCF::create(params);
  const cv::Rect2d box = ToReducedPx(box_full_px_, resize_scale_);
  kcf_box_reduced_px_ = cv::Rect(cvRound(box.x), cvRound(box.y), cvRound(box.width),
                                 cvRound(box.height));
  kcf_->init(last_reduced_, kcf_box_reduced_px_);
  // KCF learns its first model in the update after init; do that on the init frame so the
  // next Update already searches.
  cv::Rect trained_box;
  kcf_->update(last_reduced_, trained_box);
  template_ = Patch(box_full_px_);
  tracking_ = true;
  kcf_stale_ = false;
}

void DrogueTracker::Init(const cv::Mat& left_gray_full, const cv::Rect2d& box_full_px) {
  CheckInput(!left_gray_full.empty() && left_gray_full.type() == CV_8UC1,
             "DrogueTracker::Init: the image must be a non-empty 8-bit gray image");
  left_gray_full.copyTo(last_full_);
  image_size_ = left_gray_full.size();
  const std::string problem = BoxProblem(box_full_px);
  CheckInput(problem.empty(), "DrogueTracker::Init: " + problem);
  box_full_px_ = box_full_px;
  last_reduced_.release();
  Restart();
}

TrackResult DrogueTracker::Update(const cv::Mat& left_gray_full) {
  TrackResult result;
  result.resize_scale = resize_scale_;
  if (!tracking_) {
    result.message = "not tracking";
    return result;
  }
  CheckInput(left_gray_full.type() == CV_8UC1 && left_gray_full.size() == image_size_,
             "DrogueTracker::Update: the image must be 8-bit gray of the Init image's size");
  if (kcf_stale_) Restart();  // on the frame and box of the last Follow
  left_gray_full.copyTo(last_full_);
  last_reduced_ = ReduceImage(last_full_, resize_scale_);
  tracking_ = false;  // until every check has passed

  cv::Rect kcf_box;
  result.kcf_success = kcf_->update(last_reduced_, kcf_box);
  if (!result.kcf_success) {
    result.message = "KCF peak response below detect_thresh";
    return result;
  }
  // KCF keeps the box size; move our (sub-pixel, corrected) box by KCF's shift.
  const cv::Point2d shift_px =
      (Center(cv::Rect2d(kcf_box)) - Center(cv::Rect2d(kcf_box_reduced_px_))) * resize_scale_;
  result.box_full_px = box_full_px_ + shift_px;
  if (cv::norm(shift_px) >
      options_.max_motion_fraction * std::max(box_full_px_.width, box_full_px_.height)) {
    result.message = "box jumped by more than max_motion_fraction";
    return result;
  }
  if (InsideFraction(result.box_full_px, image_size_) < options_.min_inside_fraction) {
    result.message = "box left the image";
    return result;
  }
  result.confidence = Ncc(template_, Patch(result.box_full_px));
  if (result.confidence < options_.min_confidence) {
    result.message = "patch under the box does not match the template (min_confidence)";
    return result;
  }
  kcf_box_reduced_px_ = kcf_box;
  box_full_px_ = result.box_full_px;
  tracking_ = true;
  result.success = true;
  result.message = "ok";
  return result;
}

CorrectResult DrogueTracker::Correct(const cv::Rect2d& measured_box_full_px) {
  CorrectResult result;
  if (!tracking_) {
    result.message = "not tracking";
    return result;
  }
  result.message = BoxProblem(measured_box_full_px);
  if (!result.message.empty()) return result;
  const double size_change =
      std::max(std::abs(measured_box_full_px.width / box_full_px_.width - 1),
               std::abs(measured_box_full_px.height / box_full_px_.height - 1));
  if (size_change > options_.max_size_change) {
    result.message = "box size changed by more than max_size_change";
    return result;
  }
  const double center_move_px =
      cv::norm(Center(measured_box_full_px) - Center(box_full_px_));
  const int scale = ScaleFor(measured_box_full_px);
  box_full_px_ = measured_box_full_px;
  result.accepted = true;
  result.message = "ok";
  if (size_change > options_.reinit_size_change ||
      center_move_px > options_.reinit_center_px || scale != resize_scale_) {
    Restart();
    result.reinitialized = true;
  } else {
    template_ = Patch(box_full_px_);
  }
  return result;
}

CorrectResult DrogueTracker::Follow(const cv::Mat& left_gray_full,
                                    const cv::Rect2d& measured_box_full_px) {
  CorrectResult result;
  if (!tracking_) {
    result.message = "not tracking";
    return result;
  }
  CheckInput(left_gray_full.type() == CV_8UC1 && left_gray_full.size() == image_size_,
             "DrogueTracker::Follow: the image must be 8-bit gray of the Init image's size");
  result.message = BoxProblem(measured_box_full_px);
  if (!result.message.empty()) return result;
  box_full_px_ = measured_box_full_px;
  resize_scale_ = ScaleFor(box_full_px_);
  last_reduced_ = ReduceImage(left_gray_full, resize_scale_);
  kcf_stale_ = true;
  result.accepted = true;
  result.message = "ok";
  return result;
}

}  // namespace drogue
