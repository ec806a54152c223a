#include "drogue/depth/segmentation.h"

#include <opencv2/imgproc.hpp>

#include "drogue/util/error.h"
#include "drogue/util/parse_number.h"

namespace drogue {

void SegmentationOptions::Check() const {
  CheckInput(given_threshold >= 0 && given_threshold <= 255,
             "segmentation: given_threshold must be a gray level in [0, 255]");
  CheckInput(blur_sigma_px >= 0, "segmentation: blur_sigma_px must be non-negative");
  CheckInput(dilate_px >= 0, "segmentation: dilate_px must be non-negative");
}

void SegmentationOptions::SetThreshold(const std::string& text, const std::string& what) {
  if (text == "otsu") {
    threshold = Threshold::kOtsu;
  } else if (text == "none") {
    threshold = Threshold::kNone;
  } else {
    try {
      given_threshold = ParseDouble(text, what, 0, 255);
    } catch (const InputError&) {
      throw InputError(what + " '" + text + "': expected otsu, none or a gray level 0..255");
    }
    threshold = Threshold::kGiven;
  }
}

SegmentationResult SegmentRingCone(const SegmentationOptions& options, const cv::Mat& roi_gray) {
  options.Check();
  CV_Assert(roi_gray.type() == CV_8UC1);
  SegmentationResult result;
  if (roi_gray.empty()) {
    result.message = "empty ROI";
    return result;
  }
  if (options.threshold == SegmentationOptions::Threshold::kNone) {
    result.mask = cv::Mat(roi_gray.size(), CV_8UC1, cv::Scalar(255));
    result.kept_fraction = 1;
    result.success = true;
    return result;
  }
  cv::Mat smooth;  // a new buffer: the caller's ROI must stay as it is
  if (options.blur_sigma_px > 0) {
    cv::GaussianBlur(roi_gray, smooth, cv::Size(), options.blur_sigma_px);
  } else {
    smooth = roi_gray;
  }
  cv::Mat bright;
  if (options.threshold == SegmentationOptions::Threshold::kOtsu) {
    result.threshold = cv::threshold(smooth, bright, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU);
  } else {
    result.threshold = options.given_threshold;
    cv::threshold(smooth, bright, options.given_threshold, 255, cv::THRESH_BINARY);
  }
  // Which class is the ring: the majority in the ring annulus of the inscribed ellipse.
  cv::Mat annulus(roi_gray.size(), CV_8UC1, cv::Scalar(0));
  const cv::Point center(roi_gray.cols / 2, roi_gray.rows / 2);
  cv::ellipse(annulus, center, cv::Size(roi_gray.cols * 0.95 / 2, roi_gray.rows * 0.95 / 2), 0, 0,
              360, cv::Scalar(255), cv::FILLED);
  cv::ellipse(annulus, center, cv::Size(roi_gray.cols * 0.5 / 2, roi_gray.rows * 0.5 / 2), 0, 0,
              360, cv::Scalar(0), cv::FILLED);
  const double bright_in_annulus = cv::mean(bright, annulus)[0] / 255.0;
  result.ring_is_bright = bright_in_annulus >= 0.5;
  result.mask = result.ring_is_bright ? bright : 255 - bright;
  if (options.dilate_px > 0) {
    cv::dilate(result.mask, result.mask,
               cv::getStructuringElement(cv::MORPH_ELLIPSE,
                                         cv::Size(2 * options.dilate_px + 1, 2 * options.dilate_px + 1)));
  }
  result.kept_fraction = cv::countNonZero(result.mask) / static_cast<double>(result.mask.total());
  result.success = result.kept_fraction > 0;
  if (!result.success) result.message = "the threshold leaves no ring pixel";
  return result;
}

}  // namespace drogue
