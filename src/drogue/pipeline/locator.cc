#include "drogue/pipeline/locator.h"

#include <algorithm>
#include <cmath>

#include "drogue/camera/calibration_io.h"
#include "drogue/util/error.h"
#include "drogue/util/timer.h"

namespace drogue {
namespace {

// The ROI pair's options, the depth range narrowed to the hint's within the searched range
// (LocateOptions::depth_hint_tolerance); unchanged without a hint or with one outside it.
RoiPairOptions HintedRoiOptions(const LocateOptions& options,
                                const std::optional<double>& depth_hint_mm) {
  RoiPairOptions roi = options.roi;
  if (!(depth_hint_mm && *depth_hint_mm > 0)) return roi;
  const double t = 1 + options.depth_hint_tolerance;
  const double low = options.roi.min_depth_mm, high = options.roi.max_depth_mm;
  roi.min_depth_mm = std::clamp(*depth_hint_mm / t, low, high);
  roi.max_depth_mm = std::clamp(*depth_hint_mm * t, low, high);
  return roi.max_depth_mm > roi.min_depth_mm ? roi : options.roi;
}

// The stereo filter of the ROI pair's matches, with the pair's disparity range. It works in
// one column frame for both images, starting at the right ROI's first column, so that its
// x1 - x2 is the true disparity: the left ROI is placed at its offset on a canvas of that
// frame.
RectifiedFilterResult FilterInColumnFrame(const RectifiedFilterOptions& options,
                                          const RoiPair& roi, const FeatureMatchResult& matches) {
  const cv::Rect& left_rect = roi.left_roi_rect_px;
  const cv::Rect& right_rect = roi.right_roi_rect_px;
  const int offset = left_rect.x - right_rect.x;
  cv::Mat left_canvas(left_rect.height, std::max(offset + left_rect.width, right_rect.width),
                      CV_8UC1, cv::Scalar(0));
  roi.left.copyTo(left_canvas(cv::Rect(offset, 0, left_rect.width, left_rect.height)));
  cv::Mat right_canvas(left_rect.height, left_canvas.cols, CV_8UC1, cv::Scalar(0));
  roi.right.copyTo(right_canvas(cv::Rect(0, 0, right_rect.width, right_rect.height)));
  std::vector<PointMatch> framed;
  for (const PointMatch& m : matches.matches) {
    framed.push_back({m.point1_px + cv::Point2d(offset, 0), m.point2_px});
  }
  RectifiedFilterOptions stereo = options;
  stereo.min_disparity_px = roi.min_disparity_px;
  stereo.max_disparity_px = roi.max_disparity_px;
  return FilterRectifiedMatches(stereo, left_canvas, right_canvas, framed);
}

}  // namespace

void LocateOptions::Check() const {
  compensation.Check();
  roi.Check();
  segmentation.Check();
  match.Check();
  stereo.Check();
  depth.Check();
  center.Check();
  CheckInput(std::isfinite(depth_hint_tolerance) && depth_hint_tolerance > 0,
             "LocateOptions.depth_hint_tolerance must be positive");
}

void CheckBox(const cv::Rect2d& box, cv::Size image_size, double min_size_px,
              const std::string& what) {
  for (double x : {box.x, box.y, box.width, box.height}) {
    CheckInput(std::isfinite(x), what + ": non-finite value");
  }
  CheckInput(box.width >= min_size_px && box.height >= min_size_px,
             what + ": too small (width and height must be at least " +
                 std::to_string(static_cast<int>(min_size_px)) + " px)");
  CheckInput(box.x >= 0 && box.y >= 0 && box.br().x <= image_size.width &&
                 box.br().y <= image_size.height,
             what + ": outside the " + std::to_string(image_size.width) + "x" +
                 std::to_string(image_size.height) + " image");
}

Locator::Locator(const LocateOptions& options, const StereoRig& rig)
    : options_(options), rig_(rig), rect_(ComputeRectification(rig)) {
  options_.Check();
  estimator_ = CreateCenterEstimator(options_.method, options_.center);
  if (estimator_->NeedsRoiPair()) maps_ = ComputeRectificationMaps(rig_, rect_);
}

LocateResult Locator::Locate(const cv::Mat& left_raw, const cv::Mat& right_raw,
                             const cv::Rect2d& box_raw_px, const LocateHint& hint) const {
  Timer total;
  LocateResult out;
  RunStages(left_raw, right_raw, box_raw_px, hint, out);
  out.timing_ms.emplace_back("total", total.ElapsedMs());
  return out;
}

void Locator::RunStages(const cv::Mat& left_raw, const cv::Mat& right_raw,
                        const cv::Rect2d& box_raw_px, const LocateHint& hint,
                        LocateResult& out) const {
  CheckInput(left_raw.type() == CV_8UC1 && right_raw.type() == CV_8UC1,
             "locate: images must be 8-bit gray");
  CheckImageSize(rig_, left_raw.size(), "left image");
  CheckImageSize(rig_, right_raw.size(), "right image");
  const cv::Rect2d image(0, 0, rig_.image_size.width, rig_.image_size.height);
  CheckInput((box_raw_px & image).area() > 0, "locate: the box is outside the image");
  Timer stage;
  auto lap = [&](const char* name) {
    out.timing_ms.emplace_back(name, stage.ElapsedMs());
    stage.Restart();
  };
  out.roi_box_raw_px =
      options_.compensate
          ? CompensateBox(options_.compensation, box_raw_px, ResizeScale(box_raw_px.width),
                          rig_.image_size)
          : (box_raw_px & image);
  if (estimator_->NeedsRoiPair()) {
    out.roi = MakeRoiPair(HintedRoiOptions(options_, hint.depth_mm), rig_, rect_, left_raw,
                          right_raw, out.roi_box_raw_px, &maps_);
    lap("roi");
  }
  const cv::Mat empty;
  const CenterInput input{rig_, rect_, left_raw, right_raw, out.roi_box_raw_px,
                          out.roi, out.depth, hint.outline_box_px};
  if (estimator_->NeedsDepth()) {
    if (!out.roi.success) {
      out.message = "roi: " + out.roi.message;
      return;
    }
    out.segmentation = SegmentRingCone(options_.segmentation, out.roi.left);
    lap("segment");
    out.matches = MatchFeatures(options_.match, out.roi.left, out.roi.right,
                                out.segmentation.success ? out.segmentation.mask : empty);
    out.timing_ms.emplace_back("orb", out.matches.orb_ms);
    out.timing_ms.emplace_back("gms", out.matches.matching_ms + out.matches.gms_ms);
    stage.Restart();
    if (!out.matches.success) {
      out.message = "match: " + out.matches.message;
      return;
    }
    out.stereo = FilterInColumnFrame(options_.stereo, out.roi, out.matches);
    lap("stereo");
    if (!out.stereo.success) {
      out.message = "stereo: " + out.stereo.message;
      return;
    }
    const cv::Rect& left_rect = out.roi.left_roi_rect_px;
    const cv::Rect& right_rect = out.roi.right_roi_rect_px;
    std::vector<RectifiedMatch> rectified;
    const cv::Point2d frame_origin(right_rect.x, left_rect.y);
    for (const PointMatch& m : out.stereo.matches) {
      rectified.push_back({m.point1_px + frame_origin,
                           m.point2_px + frame_origin});
    }
    out.depth = BuildDepthMap(options_.depth, rect_, left_rect,
                              out.segmentation.success ? out.segmentation.mask : empty, rectified);
    lap("depth");
  }
  out.center = estimator_->Estimate(input);
  lap("center");
  out.success = out.center.success;
  out.message = out.center.message;
}

FrameResult Locator::ToFrameResult(int frame, const LocateResult& located) const {
  FrameResult r;
  r.frame = frame;
  r.method = options_.method;
  r.box_px = located.roi_box_raw_px;
  r.timing_ms = located.timing_ms;
  r.message = located.message;
  r.confidence = 0;  // a lost frame's
  if (located.success) {
    r.ok = true;
    r.center_px = located.center.center_px;
    r.center_in_left_mm = located.center.center_in_left_mm;
    r.axis_in_left = located.center.axis_in_left;
    r.confidence = located.center.confidence;
    r.sigma_px = located.center.sigma_px;
  }
  return r;
}

}  // namespace drogue
