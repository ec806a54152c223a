// Feature matching of the paper's section 2.2: ORB keypoints and descriptors in both images,
// brute-force nearest-neighbour matching of the descriptors by Hamming distance (optionally
// mutual, optionally only between keypoints a few rows apart, for rectified pairs), then the
// GMS filter of gms.h. Works on any two images; stereo-specific filtering of rectified pairs
// is in rectified_filter.h.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "drogue/match/gms.h"
#include "drogue/match/point_match.h"

namespace drogue {

struct FeatureMatchOptions {
  int num_features = 5000;  // most ORB keypoints kept per image, count
  int fast_threshold = 20;  // FAST corner threshold, gray levels
  // ORB pyramid levels, count. The two views of a stereo pair share one scale, and keypoints
  // of coarse levels are placed less precisely, so few levels suffice.
  int pyramid_levels = 3;
  double pyramid_scale = 1.2;  // ORB pyramid decimation ratio between levels, > 1
  int patch_size_px = 31;      // ORB descriptor patch and image border without keypoints, px
  bool cross_check = true;     // keep only mutual nearest neighbours
  // Rectified pairs: match only keypoints whose rows differ by at most this, px (far fewer
  // comparisons than the whole image); < 0 searches the whole image.
  double row_band_px = -1;
  bool use_gms = true;  // filter the putative matches with GMS
  GmsOptions gms;
  int min_matches = 8;  // fewest surviving matches for success, count

  // Throws InputError naming the field of any value out of range.
  void Check() const;
};

struct FeatureMatchResult {
  bool success = false;
  std::string message;
  std::vector<PointMatch> matches;  // the surviving matches
  int num_keypoints1 = 0;
  int num_keypoints2 = 0;
  int num_putative = 0;     // nearest-neighbour matches
  int num_gms_inliers = 0;  // = num_putative when use_gms is off
  double orb_ms = 0;        // keypoints and descriptors of both images
  double matching_ms = 0;   // brute-force matching
  double gms_ms = 0;
};

// Matches image1 to image2 (8-bit gray or BGR, any sizes). mask1/mask2, when not empty,
// are 8-bit single-channel images of the size of their image: keypoints only where
// non-zero. Empty or textureless images fail (success = false). Throws InputError when an
// image is not 8-bit or a mask does not fit its image.
FeatureMatchResult MatchFeatures(const FeatureMatchOptions& options, const cv::Mat& image1,
                                 const cv::Mat& image2, const cv::Mat& mask1 = cv::Mat(),
                                 const cv::Mat& mask2 = cv::Mat());

}  // namespace drogue
