#include "drogue/match/feature_match.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numeric>

#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "drogue/util/error.h"
#include "drogue/util/timer.h"

namespace drogue {
namespace {

cv::Mat ToGray(const cv::Mat& image, const std::string& what) {
  CheckInput(image.depth() == CV_8U, what + ": expected an 8-bit image");
  if (image.channels() == 1) return image;
  CheckInput(image.channels() == 3 || image.channels() == 4,
             what + ": expected 1, 3 or 4 channels");
  cv::Mat gray;
  cv::cvtColor(image, gray, image.channels() == 3 ? cv::COLOR_BGR2GRAY : cv::COLOR_BGRA2GRAY);
  return gray;
}

void CheckMask(const cv::Mat& mask, const cv::Mat& image, const std::string& what) {
  if (mask.empty()) return;
  CheckInput(mask.type() == CV_8UC1 && mask.size() == image.size(),
             what + ": expected an 8-bit single-channel mask of the image's size");
}

using Descriptor = std::array<std::uint64_t, 4>;  // one 256-bit ORB descriptor

std::vector<Descriptor> ToDescriptors(const cv::Mat& rows) {
  CV_Assert(rows.type() == CV_8UC1 && rows.cols == static_cast<int>(sizeof(Descriptor)));
  std::vector<Descriptor> descriptors(rows.rows);
  for (int i = 0; i < rows.rows; ++i)
    std::memcpy(descriptors[i].data(), rows.ptr(i), sizeof(Descriptor));
  return descriptors;
}

// The popcount instruction is ~15x faster than the portable bit count the baseline x86-64
// target compiles std::popcount to; target_clones picks it at load time where the CPU has it.
#if defined(__GNUC__) && defined(__x86_64__)
#define DROGUE_POPCOUNT_CLONES __attribute__((target_clones("popcnt", "default")))
#else
#define DROGUE_POPCOUNT_CLONES
#endif

inline int HammingDistance(const Descriptor& a, const Descriptor& b) {
  return std::popcount(a[0] ^ b[0]) + std::popcount(a[1] ^ b[1]) + std::popcount(a[2] ^ b[2]) +
         std::popcount(a[3] ^ b[3]);
}

// Brute-force nearest neighbours by Hamming distance, for every keypoint of image 1 among
// the keypoints of image 2 (only those within row_band_px rows when row_band_px >= 0).
// With cross_check, a pair is kept only when each is the other's nearest neighbour.
DROGUE_POPCOUNT_CLONES std::vector<PointMatch> MatchNearest(
    const std::vector<cv::KeyPoint>& keypoints1, const cv::Mat& descriptor_rows1,
    const std::vector<cv::KeyPoint>& keypoints2, const cv::Mat& descriptor_rows2,
    double row_band_px, bool cross_check) {
  const std::vector<Descriptor> descriptors1 = ToDescriptors(descriptor_rows1);
  const std::vector<Descriptor> descriptors2 = ToDescriptors(descriptor_rows2);
  // Image-2 keypoints sorted by row, so that a row band is a contiguous range.
  std::vector<int> order2(keypoints2.size());
  std::iota(order2.begin(), order2.end(), 0);
  std::sort(order2.begin(), order2.end(),
            [&](int a, int b) { return keypoints2[a].pt.y < keypoints2[b].pt.y; });
  std::vector<float> rows2(order2.size());
  for (size_t k = 0; k < order2.size(); ++k) rows2[k] = keypoints2[order2[k]].pt.y;

  constexpr int kNone = -1;
  std::vector<int> best12(keypoints1.size(), kNone);
  std::vector<int> best21(keypoints2.size(), kNone);
  std::vector<int> distance21(keypoints2.size(), std::numeric_limits<int>::max());
  for (size_t i = 0; i < keypoints1.size(); ++i) {
    size_t begin = 0, end = order2.size();
    if (row_band_px >= 0) {
      const float y = keypoints1[i].pt.y;
      begin = std::lower_bound(rows2.begin(), rows2.end(), y - row_band_px) - rows2.begin();
      end = std::upper_bound(rows2.begin(), rows2.end(), y + row_band_px) - rows2.begin();
    }
    int best_distance = std::numeric_limits<int>::max();
    for (size_t k = begin; k < end; ++k) {
      const int j = order2[k];
      const int distance = HammingDistance(descriptors1[i], descriptors2[j]);
      if (distance < best_distance) {
        best_distance = distance;
        best12[i] = j;
      }
      if (distance < distance21[j]) {
        distance21[j] = distance;
        best21[j] = static_cast<int>(i);
      }
    }
  }
  std::vector<PointMatch> matches;
  for (size_t i = 0; i < keypoints1.size(); ++i) {
    const int j = best12[i];
    if (j == kNone || (cross_check && best21[j] != static_cast<int>(i))) continue;
    matches.push_back({keypoints1[i].pt, keypoints2[j].pt});
  }
  return matches;
}

}  // namespace

void FeatureMatchOptions::Check() const {
  CheckInput(num_features > 0, "FeatureMatchOptions.num_features must be > 0");
  CheckInput(fast_threshold > 0 && fast_threshold < 255,
             "FeatureMatchOptions.fast_threshold must be in (0, 255)");
  CheckInput(pyramid_levels > 0, "FeatureMatchOptions.pyramid_levels must be > 0");
  CheckInput(pyramid_scale > 1, "FeatureMatchOptions.pyramid_scale must be > 1");
  CheckInput(patch_size_px >= 3, "FeatureMatchOptions.patch_size_px must be >= 3");
  CheckInput(min_matches > 0, "FeatureMatchOptions.min_matches must be > 0");
  gms.Check();
}

FeatureMatchResult MatchFeatures(const FeatureMatchOptions& options, const cv::Mat& image1,
                                 const cv::Mat& image2, const cv::Mat& mask1,
                                 const cv::Mat& mask2) {
  options.Check();
  FeatureMatchResult result;
  if (image1.empty() || image2.empty()) {
    result.message = "empty image";
    return result;
  }
  const cv::Mat gray1 = ToGray(image1, "image1");
  const cv::Mat gray2 = ToGray(image2, "image2");
  CheckMask(mask1, gray1, "mask1");
  CheckMask(mask2, gray2, "mask2");

  Timer timer;
  const cv::Ptr<cv::ORB> orb =
      cv::ORB::create(options.num_features, static_cast<float>(options.pyramid_scale),
                      options.pyramid_levels, options.patch_size_px, 0, 2, cv::ORB::HARRIS_SCORE,
                      options.patch_size_px, options.fast_threshold);
  std::vector<cv::KeyPoint> keypoints1, keypoints2;
  cv::Mat descriptors1, descriptors2;
  orb->detectAndCompute(gray1, mask1, keypoints1, descriptors1);
  orb->detectAndCompute(gray2, mask2, keypoints2, descriptors2);
  result.orb_ms = timer.ElapsedMs();
  result.num_keypoints1 = static_cast<int>(keypoints1.size());
  result.num_keypoints2 = static_cast<int>(keypoints2.size());
  if (keypoints1.empty() || keypoints2.empty()) {
    result.message = "no keypoints (textureless image?)";
    return result;
  }

  timer.Restart();
  std::vector<PointMatch> putative = MatchNearest(
      keypoints1, descriptors1, keypoints2, descriptors2, options.row_band_px, options.cross_check);
  result.matching_ms = timer.ElapsedMs();
  result.num_putative = static_cast<int>(putative.size());

  if (options.use_gms) {
    timer.Restart();
    const GmsResult gms = FilterMatchesGms(options.gms, gray1.size(), gray2.size(), putative);
    for (size_t i = 0; i < putative.size(); ++i) {
      if (gms.is_inlier[i]) result.matches.push_back(putative[i]);
    }
    result.gms_ms = timer.ElapsedMs();
  } else {
    result.matches = std::move(putative);
  }
  result.num_gms_inliers = static_cast<int>(result.matches.size());
  result.success = result.num_gms_inliers >= options.min_matches;
  result.message = result.success ? "ok" : "too few matches";
  return result;
}

}  // namespace drogue
