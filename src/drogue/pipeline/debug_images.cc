#include "drogue/pipeline/debug_images.h"

#include <algorithm>
#include <filesystem>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "drogue/util/error.h"

namespace drogue {
namespace {

void Write(const std::string& dir, const std::string& name, const cv::Mat& image) {
  if (image.empty()) return;
  const std::string path = (std::filesystem::path(dir) / name).string();
  CheckInput(cv::imwrite(path, image), path + ": cannot write image");
}

cv::Mat MatchesPicture(const LocateResult& located) {
  const cv::Mat& left = located.roi.left;
  const cv::Mat& right = located.roi.right;
  cv::Mat canvas(std::max(left.rows, right.rows), left.cols + right.cols, CV_8UC3, cv::Scalar(0));
  cv::cvtColor(left, canvas(cv::Rect(0, 0, left.cols, left.rows)), cv::COLOR_GRAY2BGR);
  cv::cvtColor(right, canvas(cv::Rect(left.cols, 0, right.cols, right.rows)), cv::COLOR_GRAY2BGR);
  const int offset = located.roi.left_roi_rect_px.x - located.roi.right_roi_rect_px.x;
  for (const PointMatch& m : located.stereo.matches) {
    // Stereo matches are in the common column frame of the right ROI (locator.cc).
    const cv::Point2d p1 = m.point1_px - cv::Point2d(offset, 0);
    const cv::Point2d p2 = m.point2_px + cv::Point2d(left.cols, 0);
    cv::circle(canvas, p1, 2, cv::Scalar(0, 255, 0), 1, cv::LINE_AA);
    cv::circle(canvas, p2, 2, cv::Scalar(0, 255, 0), 1, cv::LINE_AA);
    cv::line(canvas, p1, p2, cv::Scalar(0, 200, 255), 1, cv::LINE_AA);
  }
  return canvas;
}

cv::Mat DepthPicture(const DepthMapResult& depth) {
  if (depth.depth_mm.empty()) return {};
  double z_min = 1e300, z_max = 0;
  for (const StereoPoint& p : depth.points) {
    z_min = std::min(z_min, p.point_in_left_mm.z);
    z_max = std::max(z_max, p.point_in_left_mm.z);
  }
  cv::Mat scaled(depth.depth_mm.size(), CV_8UC1, cv::Scalar(0));
  cv::Mat valid = depth.depth_mm > 0;
  if (z_max > z_min) {
    cv::Mat normalized = (depth.depth_mm - z_min) * (254.0 / (z_max - z_min)) + 1;
    normalized.convertTo(scaled, CV_8UC1);
  }
  cv::Mat color;
  cv::applyColorMap(255 - scaled, color, cv::COLORMAP_JET);
  color.setTo(cv::Scalar(0, 0, 0), ~valid);
  cv::Mat big;
  cv::resize(color, big, cv::Size(), 4, 4, cv::INTER_NEAREST);
  return big;
}

// Fig. 4: stage-2 profile (gray), its double Gaussian (blue), stage-3 points (orange),
// the final ring edges (red) and the center (green); x in px from the ROI corner.
cv::Mat ProfilePicture(const MidlineFit& line) {
  if (line.profile_cells.empty()) return {};
  constexpr int kWidth = 800, kHeight = 400, kMargin = 20;
  const double x_max = line.profile_cells.back().x * line.grid_factor + 1;
  double y_max = 1;
  for (const cv::Point2d& s : line.profile_cells) y_max = std::max(y_max, s.y);
  for (const cv::Point2d& s : line.points_px) y_max = std::max(y_max, s.y);
  y_max *= 1.1;
  auto to_canvas = [&](double x_px, double y) {
    return cv::Point2d(kMargin + x_px / x_max * (kWidth - 2 * kMargin),
                       kHeight - kMargin - y / y_max * (kHeight - 2 * kMargin));
  };
  cv::Mat canvas(kHeight, kWidth, CV_8UC3, cv::Scalar(255, 255, 255));
  for (const cv::Point2d& s : line.profile_cells) {
    cv::circle(canvas, to_canvas(s.x * line.grid_factor, s.y), 2, cv::Scalar(120, 120, 120),
               cv::FILLED, cv::LINE_AA);
  }
  for (const cv::Point2d& s : line.points_px) {
    cv::circle(canvas, to_canvas(s.x, s.y), 2, cv::Scalar(0, 140, 255), cv::FILLED, cv::LINE_AA);
  }
  if (line.fit.success) {
    std::vector<cv::Point> curve;
    for (int i = 0; i < kWidth; ++i) {
      const double x_cells = i * x_max / kWidth / line.grid_factor;
      curve.push_back(to_canvas(x_cells * line.grid_factor, line.fit.model(x_cells)));
    }
    cv::polylines(canvas, curve, false, cv::Scalar(200, 60, 0), 2, cv::LINE_AA);
  }
  for (double e : {line.edges_px.e1, line.edges_px.e2, line.edges_px.e3, line.edges_px.e4}) {
    cv::line(canvas, to_canvas(e, 0), to_canvas(e, y_max), cv::Scalar(0, 0, 220), 1, cv::LINE_AA);
  }
  cv::line(canvas, to_canvas(line.center_px, 0), to_canvas(line.center_px, y_max),
           cv::Scalar(0, 180, 0), 2, cv::LINE_AA);
  return canvas;
}

}  // namespace

void WriteDebugImages(const std::string& dir, const LocateResult& located) {
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  CheckInput(!error, dir + ": cannot create directory");
  Write(dir, "roi_left.png", located.roi.left);
  Write(dir, "roi_right.png", located.roi.right);
  Write(dir, "mask.png", located.segmentation.mask);
  if (!located.roi.left.empty()) Write(dir, "matches.png", MatchesPicture(located));
  Write(dir, "depth.png", DepthPicture(located.depth));
  if (const auto* midlines = std::get_if<PaperDiagnostics>(&located.center.diagnostics)) {
    Write(dir, "profile_horizontal.png", ProfilePicture(midlines->horizontal));
    Write(dir, "profile_vertical.png", ProfilePicture(midlines->vertical));
  }
}

}  // namespace drogue
