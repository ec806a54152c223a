// The boosted classifier of the drogue detector (paper, section 2.1: AdaBoost combines many
// weak classifiers into a strong one) as a soft cascade.
//
// Training is Real AdaBoost (Schapire & Singer 1999, confidence-rated predictions) with
// depth-2 trees over window features (channel_features.h): each node takes the split that
// minimizes Z = 2 Σ_sides sqrt(W+ W-), each leaf outputs 1/2 ln(W+ / W-), the sample
// weights are multiplied by exp(-y h(x)). Splits are searched over features quantized to
// 64 quantile bins (histograms: one pass over the samples per tree level). We do not use
// cv::ml::Boost: its exact split search over every sample value is far too slow for a
// bootstrapped training of ~20000 samples of 512 features and 200 trees, and the histogram
// search trains the same model family.
// After training, a rejection threshold after every tree turns the sum into a soft cascade
// (Bourdev & Brandt 2005): a window whose partial score falls below cascade_threshold (the
// constant -1 of Dollár's ACF detector) is rejected, so most background windows cost a few
// trees; where a kept training positive has a lower partial score ("direct backward
// pruning", Zhang & Viola 2007), the threshold is lowered to it, so that the cascade never
// rejects a kept training positive.
// Score = sum of the trees' leaf values; > 0 means "drogue" at the boosting decision.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace drogue {

struct BoostedTreeNode {
  int feature = -1;      // split feature (-1: leaf)
  float threshold = 0;   // go to `left` when feature value <= threshold, else `right`
  int left = -1;         // child node indices in the tree
  int right = -1;
  float value = 0;       // leaf value (score contribution)
};

struct BoostedModel {
  std::vector<std::vector<BoostedTreeNode>> trees;  // node 0 is each tree's root
  std::vector<float> rejection_thresholds;          // one per tree (soft cascade)

  // The score of the window whose feature f is feature(f); false (and score = the partial
  // sum) when the soft cascade rejected it before the last tree.
  template <typename FeatureFn>
  bool Score(FeatureFn feature, float* score) const {
    float sum = 0;
    for (size_t t = 0; t < trees.size(); ++t) {
      const std::vector<BoostedTreeNode>& tree = trees[t];
      int node = 0;
      while (tree[node].feature >= 0) {
        node = feature(tree[node].feature) <= tree[node].threshold ? tree[node].left
                                                                    : tree[node].right;
      }
      sum += tree[node].value;
      if (sum < rejection_thresholds[t]) {
        *score = sum;
        return false;
      }
    }
    *score = sum;
    return true;
  }
};

struct BoostTrainingOptions {
  int num_trees = 200;             // weak classifiers, count
  int max_depth = 2;               // depth of each tree, levels
  double cascade_recall = 0.995;   // training positives the soft cascade keeps, fraction
  double cascade_threshold = -1;   // partial score below which a window is rejected

  void Check() const;
};

// Trains on rows of kNumFeatures floats (CV_32FC1): positives and negatives. Deterministic
// (no random draw; the same samples give the same model).
// Throws InputError for bad options or empty / malformed sample matrices.
BoostedModel TrainBoostedModel(const BoostTrainingOptions& options, const cv::Mat& positives,
                               const cv::Mat& negatives);

// Scores of every row of `samples` (full sums, ignoring the cascade).
std::vector<float> ScoreRows(const BoostedModel& model, const cv::Mat& samples);

// OpenCV FileStorage (YAML or gzipped, by extension). Read throws InputError naming the
// file for an unreadable or malformed model.
void WriteBoostedModel(const BoostedModel& model, const std::string& path);
BoostedModel ReadBoostedModel(const std::string& path);

}  // namespace drogue
