#include "drogue/detect/detector.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numeric>

#include <opencv2/imgproc.hpp>

#include "drogue/detect/channel_features.h"
#include "drogue/detect/resize_area.h"
#include "drogue/util/error.h"
#include "drogue/util/image.h"

namespace drogue {
namespace {

class BoostedDetector : public Detector {
 public:
  explicit BoostedDetector(const DetectorOptions& options)
      : options_(options),
        model_(ReadBoostedModel(options.model_path.empty() ? DefaultDetectorModelPath()
                                                           : options.model_path)) {}

  DetectionResult Detect(const cv::Mat& left_gray_full) const override {
    CheckInput(!left_gray_full.empty() && left_gray_full.type() == CV_8UC1,
               "Detect: the image must be a non-empty 8-bit gray image");
    DetectionResult result;
    const cv::Mat reduced = ReduceImage(left_gray_full, options_.resize_scale);
    DetectorOptions scan = options_;  // down to score 0, for the neighbours
    scan.score_threshold = std::min(options_.score_threshold, 0.0);
    std::vector<Detection> windows =
        WithNeighbors(ScanImage(model_, scan, reduced, &result.windows_scanned),
                      options_.score_threshold, options_.min_neighbors);
    for (Detection& window : windows) {
      const cv::Rect2d& b = window.box_full_px;
      const double s = options_.resize_scale;
      window.box_full_px = {b.x * s, b.y * s, b.width * s, b.height * s};
    }
    result.detections =
        SuppressNonMaxima(std::move(windows), options_.nms_iou, options_.max_detections);
    result.success = !result.detections.empty();
    result.message = result.success ? "ok" : "no window passed score_threshold";
    return result;
  }

 private:
  DetectorOptions options_;
  BoostedModel model_;
};

}  // namespace

void DetectorOptions::Check() const {
  CheckInput(resize_scale >= 1, "DetectorOptions.resize_scale must be >= 1");
  CheckInput(min_box_px > 0, "DetectorOptions.min_box_px must be > 0");
  CheckInput(max_box_px >= min_box_px, "DetectorOptions.max_box_px must be >= min_box_px");
  CheckInput(scale_step > 1, "DetectorOptions.scale_step must be > 1");
  CheckInput(stride_px >= 1, "DetectorOptions.stride_px must be >= 1");
  CheckInput(min_neighbors >= 0, "DetectorOptions.min_neighbors must be >= 0");
  CheckInput(nms_iou > 0 && nms_iou <= 1, "DetectorOptions.nms_iou must be in (0, 1]");
  CheckInput(max_detections >= 1, "DetectorOptions.max_detections must be >= 1");
}

std::unique_ptr<Detector> CreateDetector(const DetectorOptions& options) {
  options.Check();
  return std::make_unique<BoostedDetector>(options);
}

std::string DefaultDetectorModelPath() {
  const std::filesystem::path model = "detector/drogue_boost.yaml.gz";
  std::error_code error;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", error);
  if (!error) {
    const std::filesystem::path installed =
        exe.parent_path().parent_path() / "share/drogue" / model;
    if (std::filesystem::is_regular_file(installed, error)) return installed.string();
  }
  return (std::filesystem::path(DROGUE_DATA_DIR) / model).string();
}

std::vector<ScanLevel> MakeScanPyramid(const DetectorOptions& options, const cv::Mat& gray) {
  constexpr int kMarginPx = (kWindowPx - kObjectPx) / 2;
  std::vector<ScanLevel> levels;
  // Level factor f: one level pixel is f pixels of `gray`; the object is kObjectPx * f.
  const double s = options.resize_scale;
  for (double f = options.min_box_px / (s * kObjectPx); f * kObjectPx * s <= options.max_box_px;
       f *= options.scale_step) {
    const cv::Size level_size(cvRound(gray.cols / f), cvRound(gray.rows / f));
    if (level_size.width < kObjectPx || level_size.height < kObjectPx) break;
    ScanLevel level;
    if (f > 1 && level_size != gray.size()) {
      level.image = ResizeArea(gray, level_size);  // cv::INTER_AREA's result
    } else {
      cv::resize(gray, level.image, level_size, 0, 0, cv::INTER_LINEAR);
    }
    level.fx = static_cast<double>(gray.cols) / level_size.width;
    level.fy = static_cast<double>(gray.rows) / level_size.height;
    // Border replicated by the window's margin, so that a drogue touching the border can
    // still sit in the center of a window (training crops replicate the border too).
    cv::copyMakeBorder(level.image, level.image, kMarginPx, kMarginPx, kMarginPx, kMarginPx,
                       cv::BORDER_REPLICATE);
    levels.push_back(std::move(level));
  }
  return levels;
}

namespace {

// The boosted score of a window of one pyramid level, given by its upper-left corner (level
// px), from the channels of the level's sub-image whose corner is `origin` (level px, a
// multiple of grid_px); false when the soft cascade rejects the window.
class WindowScorer {
 public:
  WindowScorer(const BoostedModel& model, const cv::Mat& sub_image, cv::Point origin, int grid_px)
      : model_(model),
        channels_(ComputeChannels(sub_image, grid_px)),
        offsets_(FeatureOffsets(channels_)),
        origin_(origin) {}

  bool Score(int x0, int y0, float* score) const {
    const int g = channels_.grid_px;
    const float* window = channels_.planes[0].ptr<float>() +
                          (y0 - origin_.y) / g * channels_.planes[0].step1() +
                          (x0 - origin_.x) / g;
    return model_.Score([&](int f) { return window[offsets_[f]]; }, score);
  }

 private:
  const BoostedModel& model_;
  Channels channels_;
  std::vector<int> offsets_;
  cv::Point origin_;
};

}  // namespace

std::vector<Detection> ScanImage(const BoostedModel& model, const DetectorOptions& options,
                                 const cv::Mat& gray, int* windows_scanned) {
  options.Check();
  CheckInput(!gray.empty() && gray.type() == CV_8UC1,
             "ScanImage: the image must be a non-empty 8-bit gray image");
  // Windows start on multiples of the stride: the channels are needed only at those.
  const int grid_px = std::gcd(options.stride_px, kCellPx);
  const int reach = options.refine ? options.stride_px - 1 : 0;  // refinement, level px
  // Margin of the refinement's channels beyond its windows: the Sobel and the 11 px
  // normalization box see the same pixels as on the whole level.
  constexpr int kChannelMarginPx = 8;
  std::vector<Detection> detections;
  int scanned = 0;
  for (const ScanLevel& level : MakeScanPyramid(options, gray)) {
    const cv::Rect level_rect(0, 0, level.image.cols, level.image.rows);
    const auto add = [&](int x0, int y0, float score) {
      detections.push_back(
          {cv::Rect2d(x0 * level.fx, y0 * level.fy, kObjectPx * level.fx, kObjectPx * level.fy),
           score});
    };
    const WindowScorer coarse(model, level.image, {0, 0}, grid_px);
    std::vector<cv::Point> seeds;  // windows of the boosting decision, refined around
    for (int y0 = 0; y0 + kWindowPx <= level.image.rows; y0 += options.stride_px) {
      for (int x0 = 0; x0 + kWindowPx <= level.image.cols; x0 += options.stride_px) {
        ++scanned;
        float score = 0;
        if (!coarse.Score(x0, y0, &score)) continue;
        if (reach > 0 && score >= 0) seeds.emplace_back(x0, y0);
        if (score >= options.score_threshold) add(x0, y0, score);
      }
    }
    if (seeds.empty()) continue;
    // Every window within `reach` of a seed, at a 1 px step, on channels of the sub-image
    // that holds them all.
    cv::Rect span = cv::boundingRect(seeds);
    span = cv::Rect(span.x - reach, span.y - reach, span.width + 2 * reach, span.height + 2 * reach) &
           cv::Rect(0, 0, level.image.cols - kWindowPx + 1, level.image.rows - kWindowPx + 1);
    const cv::Rect sub =
        cv::Rect(span.x - kChannelMarginPx, span.y - kChannelMarginPx,
                 span.width + kWindowPx - 1 + 2 * kChannelMarginPx,
                 span.height + kWindowPx - 1 + 2 * kChannelMarginPx) &
        level_rect;
    const WindowScorer fine(model, level.image(sub), sub.tl(), 1);
    cv::Mat tried = cv::Mat::zeros(span.size(), CV_8U);
    for (const cv::Point& seed : seeds) {
      for (int y0 = seed.y - reach; y0 <= seed.y + reach; ++y0) {
        for (int x0 = seed.x - reach; x0 <= seed.x + reach; ++x0) {
          const cv::Point at(x0, y0);
          if (!span.contains(at) || (x0 % options.stride_px == 0 && y0 % options.stride_px == 0))
            continue;  // outside the level, or a window of the coarse scan
          uchar& done = tried.at<uchar>(at - span.tl());
          if (done) continue;
          done = 1;
          ++scanned;
          float score = 0;
          if (fine.Score(x0, y0, &score) && score >= options.score_threshold) add(x0, y0, score);
        }
      }
    }
  }
  if (windows_scanned) *windows_scanned = scanned;
  return detections;
}

double IntersectionOverUnion(const cv::Rect2d& a, const cv::Rect2d& b) {
  const double intersection = (a & b).area();
  const double union_area = a.area() + b.area() - intersection;
  return union_area > 0 ? intersection / union_area : 0;
}

std::vector<Detection> WithNeighbors(const std::vector<Detection>& windows,
                                     double score_threshold, int min_neighbors) {
  std::vector<Detection> kept;
  for (size_t i = 0; i < windows.size(); ++i) {
    if (windows[i].score < score_threshold) continue;
    int neighbors = 0;
    for (size_t j = 0; j < windows.size() && neighbors < min_neighbors; ++j) {
      neighbors += j != i && windows[j].score >= 0 &&
                   IntersectionOverUnion(windows[i].box_full_px, windows[j].box_full_px) >
                       kNeighborIou;
    }
    if (neighbors >= min_neighbors) kept.push_back(windows[i]);
  }
  return kept;
}

std::vector<Detection> SuppressNonMaxima(std::vector<Detection> detections, double iou,
                                         int max_count) {
  std::stable_sort(detections.begin(), detections.end(),
                   [](const Detection& a, const Detection& b) { return a.score > b.score; });
  std::vector<Detection> kept;
  for (const Detection& candidate : detections) {
    if (static_cast<int>(kept.size()) >= max_count) break;
    const bool overlaps = std::any_of(kept.begin(), kept.end(), [&](const Detection& k) {
      return IntersectionOverUnion(k.box_full_px, candidate.box_full_px) > iou;
    });
    if (!overlaps) kept.push_back(candidate);
  }
  return kept;
}

}  // namespace drogue
