#include "drogue/pipeline/overlay.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "drogue/util/error.h"

namespace drogue {
namespace {

const cv::Scalar kBoxColor(0, 255, 0);
const cv::Scalar kSigmaColor(0, 255, 255);
const cv::Scalar kAxisColor(255, 255, 0);
const cv::Scalar kTextColor(255, 255, 255);
const cv::Scalar kLostColor(0, 0, 255);
constexpr double kSigmaCircleScale = 3;  // the circle's radius in sigmas
constexpr double kMinSigmaCirclePx = 8;
constexpr double kAxisLengthMm = 200;
constexpr int kLostBorderPx = 6;
// Sub-pixel drawing: coordinates in 1/16 px (cv::circle's `shift`).
constexpr int kShift = 4;
constexpr double kSubPixel = 1 << kShift;

cv::Point Fixed(cv::Point2d p) {
  return cv::Point(cvRound(p.x * kSubPixel), cvRound(p.y * kSubPixel));
}

std::string Extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

// True for .avi or .mp4, false for a name without extension (a directory).
bool IsVideoPath(const std::string& out) {
  const std::string ext = Extension(out);
  CheckInput(ext == ".avi" || ext == ".mp4" || ext.empty(),
             "--overlay " + out +
                 ": expected a .avi or .mp4 video, or a name without extension (a directory "
                 "of PNGs)");
  return !ext.empty();
}

}  // namespace

cv::Mat DrawOverlay(const cv::Mat& left_gray, const FrameResult& result, const StereoRig& rig) {
  cv::Mat image;
  if (left_gray.size() != rig.image_size) {  // an unreadable frame
    image = cv::Mat::zeros(rig.image_size, CV_8UC3);
  } else {
    cv::cvtColor(left_gray, image, cv::COLOR_GRAY2BGR);
  }
  const double scale = std::max(0.5, image.cols / 1500.0);  // text size for the image
  const int thickness = std::max(1, cvRound(scale * 2));
  std::string text = "frame " + std::to_string(result.frame);
  if (result.box_px) {
    const cv::Rect2d& b = *result.box_px;
    cv::rectangle(image, Fixed(b.tl()), Fixed(b.br()), kBoxColor, thickness, cv::LINE_AA, kShift);
  }
  if (result.ok) {
    const cv::Point2d center = *result.center_px;
    if (result.center_in_left_mm && result.axis_in_left) {
      const cv::Point3d tip = *result.center_in_left_mm +
                              cv::Point3d(*result.axis_in_left * kAxisLengthMm);
      cv::line(image, Fixed(center), Fixed(ProjectToLeft(rig, {tip})[0]), kAxisColor, thickness,
               cv::LINE_AA, kShift);
    }
    const double radius = std::max(kMinSigmaCirclePx, kSigmaCircleScale * result.sigma_px.value_or(0));
    cv::circle(image, Fixed(center), cvRound(radius * kSubPixel), kSigmaColor, thickness,
               cv::LINE_AA, kShift);
    cv::circle(image, Fixed(center), kOverlayCenterDotPx << kShift, kOverlayCenterColor,
               cv::FILLED, cv::LINE_8, kShift);
    text += "  ok";
    if (result.confidence) text += cv::format("  confidence %.2f", *result.confidence);
    if (result.sigma_px) text += cv::format("  sigma %.3f px", *result.sigma_px);
  } else {
    cv::rectangle(image, cv::Rect(0, 0, image.cols, image.rows), kLostColor, 2 * kLostBorderPx);
    text += "  LOST" + (result.message.empty() ? "" : ": " + result.message);
  }
  const int baseline = cvRound(30 * scale) + kLostBorderPx;
  cv::putText(image, text, cv::Point(kLostBorderPx + 4, baseline), cv::FONT_HERSHEY_SIMPLEX,
              scale, result.ok ? kTextColor : kLostColor, thickness, cv::LINE_AA);
  return image;
}

OverlayWriter::OverlayWriter(const std::string& out, double fps)
    : out_(out),
      fps_(fps),
      video_(IsVideoPath(out)),
      output_(out, !video_) {
  CheckInput(fps > 0, "--overlay " + out + ": the frame rate must be positive");
  fourcc_ = Extension(out) == ".avi" ? cv::VideoWriter::fourcc('M', 'J', 'P', 'G')
                                     : cv::VideoWriter::fourcc('m', 'p', '4', 'v');
}

void OverlayWriter::Add(const cv::Mat& left_gray, const FrameResult& result,
                        const StereoRig& rig) {
  const cv::Mat image = DrawOverlay(left_gray, result, rig);
  if (!video_) {
    const std::string path =
        (std::filesystem::path(output_.temp_path()) / cv::format("%06d.png", result.frame))
            .string();
    CheckInput(cv::imwrite(path, image), out_ + ": cannot write " + path);
    return;
  }
  if (!writer_.isOpened()) {
    writer_.open(output_.temp_path(), cv::CAP_FFMPEG, fourcc_, fps_, image.size());
    if (!writer_.isOpened()) writer_.open(output_.temp_path(), fourcc_, fps_, image.size());
    CheckInput(writer_.isOpened(), out_ + ": cannot write the video");
  }
  writer_.write(image);
}

void OverlayWriter::Commit() {
  writer_.release();
  output_.Commit();
}

}  // namespace drogue
