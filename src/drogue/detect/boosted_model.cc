#include "drogue/detect/boosted_model.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "drogue/detect/channel_features.h"
#include "drogue/util/error.h"
#include "drogue/util/file.h"

namespace drogue {
namespace {

// Features quantized to at most kBins bins by per-feature quantile edges; bin b holds
// values in (edges[b-1], edges[b]] (bin 0: <= edges[0]; the last: > the last edge).
constexpr int kBins = 64;

struct QuantizedSamples {
  std::vector<std::vector<float>> edges;  // per feature, increasing
  cv::Mat bins;                           // CV_8U, one row per sample
};

QuantizedSamples Quantize(const cv::Mat& samples) {
  QuantizedSamples q;
  q.edges.resize(kNumFeatures);
  q.bins.create(samples.rows, kNumFeatures, CV_8U);
  std::vector<float> values(samples.rows);
  for (int f = 0; f < kNumFeatures; ++f) {
    for (int r = 0; r < samples.rows; ++r) values[r] = samples.at<float>(r, f);
    std::sort(values.begin(), values.end());
    std::vector<float>& edges = q.edges[f];
    for (int b = 1; b < kBins; ++b) {
      const float edge = values[static_cast<size_t>(b) * (values.size() - 1) / kBins];
      if (edges.empty() || edge > edges.back()) edges.push_back(edge);
    }
    for (int r = 0; r < samples.rows; ++r) {
      q.bins.at<uchar>(r, f) = static_cast<uchar>(
          std::lower_bound(edges.begin(), edges.end(), samples.at<float>(r, f)) - edges.begin());
    }
  }
  return q;
}

// Real AdaBoost's leaf value, 1/2 ln(W+ / W-), smoothed and clipped to ±kMaxLeafValue (as
// in Dollár's toolbox) so that a pure leaf does not dominate the sum.
constexpr double kMaxLeafValue = 4;
float LeafValue(double w_pos, double w_neg, double eps) {
  return static_cast<float>(
      std::clamp(0.5 * std::log((w_pos + eps) / (w_neg + eps)), -kMaxLeafValue, kMaxLeafValue));
}

struct SplitChoice {
  int feature = -1;
  int bin = 0;        // left: bins <= bin
  double z = std::numeric_limits<double>::max();  // 2 Σ sqrt(W+ W-) of the two sides
  double w[2][2] = {};  // [side][class] weights
};

// The best split, by Real AdaBoost's Z, of the samples `members` (weights w, labels y).
SplitChoice BestSplit(const QuantizedSamples& q, const std::vector<int>& members,
                      const std::vector<double>& w, const std::vector<int>& y) {
  SplitChoice best;
  std::vector<double> hist(static_cast<size_t>(kNumFeatures) * kBins * 2, 0.0);
  double total[2] = {0, 0};
  for (int i : members) {
    const uchar* row = q.bins.ptr<uchar>(i);
    double* h = hist.data() + y[i];
    for (int f = 0; f < kNumFeatures; ++f) h[(f * kBins + row[f]) * 2] += w[i];
    total[y[i]] += w[i];
  }
  for (int f = 0; f < kNumFeatures; ++f) {
    const int num_bins = static_cast<int>(q.edges[f].size()) + 1;
    double left[2] = {0, 0};
    for (int b = 0; b + 1 < num_bins; ++b) {
      left[0] += hist[(f * kBins + b) * 2];
      left[1] += hist[(f * kBins + b) * 2 + 1];
      const double right[2] = {total[0] - left[0], total[1] - left[1]};
      const double z = 2 * (std::sqrt(std::max(0.0, left[0] * left[1])) +
                            std::sqrt(std::max(0.0, right[0] * right[1])));
      if (z < best.z) {
        best.feature = f;
        best.bin = b;
        best.z = z;
        best.w[0][0] = left[0], best.w[0][1] = left[1];
        best.w[1][0] = right[0], best.w[1][1] = right[1];
      }
    }
  }
  return best;
}

float TreeValue(const std::vector<BoostedTreeNode>& tree, const float* features) {
  int node = 0;
  while (tree[node].feature >= 0) {
    node = features[tree[node].feature] <= tree[node].threshold ? tree[node].left
                                                                 : tree[node].right;
  }
  return tree[node].value;
}

}  // namespace

void BoostTrainingOptions::Check() const {
  CheckInput(num_trees >= 1, "BoostTrainingOptions.num_trees must be >= 1");
  CheckInput(max_depth >= 1 && max_depth <= 8, "BoostTrainingOptions.max_depth must be in [1, 8]");
  CheckInput(cascade_recall > 0 && cascade_recall <= 1,
             "BoostTrainingOptions.cascade_recall must be in (0, 1]");
  CheckInput(std::isfinite(cascade_threshold), "BoostTrainingOptions.cascade_threshold must be finite");
}

BoostedModel TrainBoostedModel(const BoostTrainingOptions& options, const cv::Mat& positives,
                               const cv::Mat& negatives) {
  options.Check();
  for (const cv::Mat* samples : {&positives, &negatives}) {
    CheckInput(samples->rows > 0 && samples->cols == kNumFeatures &&
                   samples->type() == CV_32FC1,
               "TrainBoostedModel: samples must be non-empty CV_32FC1 rows of kNumFeatures");
  }
  cv::Mat samples;
  cv::vconcat(positives, negatives, samples);
  const QuantizedSamples q = Quantize(samples);
  const int n = samples.rows;
  std::vector<int> y(n);  // 1 = positive (class index), 0 = negative
  std::vector<double> w(n);
  for (int i = 0; i < n; ++i) {
    y[i] = i < positives.rows ? 1 : 0;
    w[i] = 0.5 / (y[i] ? positives.rows : negatives.rows);  // both classes weigh 1/2
  }
  const double eps = 0.1 / n;  // leaf smoothing, of the order of one sample's weight
  std::vector<int> all(n);
  for (int i = 0; i < n; ++i) all[i] = i;

  BoostedModel model;
  for (int t = 0; t < options.num_trees; ++t) {
    // Grow a tree of max_depth levels breadth-first; each node takes its best split.
    std::vector<BoostedTreeNode> tree(1);
    std::vector<std::vector<int>> node_members = {all};
    std::vector<int> depth = {0};
    for (size_t k = 0; k < tree.size(); ++k) {
      const std::vector<int>& members = node_members[k];
      double w_node[2] = {0, 0};
      for (int i : members) w_node[y[i]] += w[i];
      tree[k].value = LeafValue(w_node[1], w_node[0], eps);
      if (depth[k] >= options.max_depth || members.size() < 2) continue;
      const SplitChoice split = BestSplit(q, members, w, y);
      if (split.feature < 0) continue;
      tree[k].feature = split.feature;
      tree[k].threshold = q.edges[split.feature][split.bin];
      std::vector<int> left, right;
      for (int i : members) {
        (q.bins.at<uchar>(i, split.feature) <= split.bin ? left : right).push_back(i);
      }
      tree[k].left = static_cast<int>(tree.size());
      tree[k].right = tree[k].left + 1;
      tree.resize(tree.size() + 2);
      node_members.push_back(std::move(left));
      node_members.push_back(std::move(right));
      depth.push_back(depth[k] + 1);
      depth.push_back(depth[k] + 1);
    }
    // Reweight: w_i *= exp(-y_i h(x_i)) with y_i in {-1, +1}, then normalize.
    double sum = 0;
    for (size_t k = 0; k < tree.size(); ++k) {
      if (tree[k].feature >= 0) continue;
      for (int i : node_members[k]) {
        w[i] *= std::exp(y[i] ? -tree[k].value : tree[k].value);
        sum += w[i];
      }
    }
    for (double& wi : w) wi /= sum;
    model.trees.push_back(std::move(tree));
  }

  // Soft cascade: keep the best cascade_recall of the positives; the threshold after tree
  // t is the lowest partial sum of a kept positive there.
  std::vector<std::pair<float, int>> ranked;
  for (int r = 0; r < positives.rows; ++r) {
    float score = 0;
    for (const auto& tree : model.trees) score += TreeValue(tree, positives.ptr<float>(r));
    ranked.push_back({score, r});
  }
  std::sort(ranked.begin(), ranked.end(), std::greater<>());
  const size_t kept = std::max<size_t>(1, static_cast<size_t>(options.cascade_recall *
                                                              ranked.size()));
  model.rejection_thresholds.assign(model.trees.size(), std::numeric_limits<float>::max());
  for (size_t k = 0; k < kept; ++k) {
    const float* features = positives.ptr<float>(ranked[k].second);
    float partial = 0;
    for (size_t t = 0; t < model.trees.size(); ++t) {
      partial += TreeValue(model.trees[t], features);
      model.rejection_thresholds[t] = std::min(model.rejection_thresholds[t], partial);
    }
  }
  for (float& threshold : model.rejection_thresholds) {
    threshold = std::min(threshold - 1e-4f,  // float round-off
                         static_cast<float>(options.cascade_threshold));
  }
  return model;
}

std::vector<float> ScoreRows(const BoostedModel& model, const cv::Mat& samples) {
  std::vector<float> scores;
  for (int r = 0; r < samples.rows; ++r) {
    float score = 0;
    for (const auto& tree : model.trees) score += TreeValue(tree, samples.ptr<float>(r));
    scores.push_back(score);
  }
  return scores;
}

void WriteBoostedModel(const BoostedModel& model, const std::string& path) {
  cv::FileStorage fs(path, cv::FileStorage::WRITE);
  CheckInput(fs.isOpened(), "cannot write the detector model " + path);
  fs << "num_features" << kNumFeatures << "window_px" << kWindowPx << "object_px" << kObjectPx;
  fs << "trees" << "[";
  for (size_t t = 0; t < model.trees.size(); ++t) {
    std::vector<int> features, left, right;
    std::vector<float> thresholds, values;
    for (const BoostedTreeNode& node : model.trees[t]) {
      features.push_back(node.feature);
      thresholds.push_back(node.threshold);
      left.push_back(node.left);
      right.push_back(node.right);
      values.push_back(node.value);
    }
    fs << "{" << "feature" << features << "threshold" << thresholds << "left" << left
       << "right" << right << "value" << values << "rejection" << model.rejection_thresholds[t]
       << "}";
  }
  fs << "]";
}

namespace {

// The trees of an opened model file; OpenCV throws for a node of the wrong kind.
BoostedModel ReadTrees(const cv::FileStorage& fs, const std::string& path) {
  CheckInput(static_cast<int>(fs["num_features"]) == kNumFeatures &&
                 static_cast<int>(fs["window_px"]) == kWindowPx &&
                 static_cast<int>(fs["object_px"]) == kObjectPx,
             "detector model " + path + ": made for other features (num_features, window_px)");
  const cv::FileNode trees = fs["trees"];
  CheckInput(trees.isSeq() && trees.size() > 0, "detector model " + path + ": no trees");
  BoostedModel model;
  for (const cv::FileNode& t : trees) {
    std::vector<int> features, left, right;
    std::vector<float> thresholds, values;
    t["feature"] >> features;
    t["threshold"] >> thresholds;
    t["left"] >> left;
    t["right"] >> right;
    t["value"] >> values;
    const size_t n = features.size();
    CheckInput(n > 0 && thresholds.size() == n && left.size() == n && right.size() == n &&
                   values.size() == n,
               "detector model " + path + ": malformed tree");
    std::vector<BoostedTreeNode> tree(n);
    for (size_t i = 0; i < n; ++i) {
      const bool leaf = features[i] < 0;
      CheckInput(features[i] < kNumFeatures && std::isfinite(thresholds[i]) &&
                     std::isfinite(values[i]) &&
                     (leaf || (left[i] > static_cast<int>(i) && left[i] < static_cast<int>(n) &&
                               right[i] > static_cast<int>(i) && right[i] < static_cast<int>(n))),
                 "detector model " + path + ": malformed tree node");
      tree[i] = {features[i], thresholds[i], left[i], right[i], values[i]};
    }
    model.trees.push_back(tree);
    const double rejection = t["rejection"].real();
    CheckInput(std::isfinite(rejection), "detector model " + path + ": malformed rejection");
    model.rejection_thresholds.push_back(static_cast<float>(rejection));
  }
  return model;
}

}  // namespace

BoostedModel ReadBoostedModel(const std::string& path) {
  CheckRegularFile(path, "detector model file");
  cv::FileStorage fs;
  try {
    fs.open(path, cv::FileStorage::READ);
  } catch (const cv::Exception& e) {
    // OpenCV's parse errors carry "FILE(LINE): problem" in e.func.
    throw InputError("cannot parse the detector model " + path +
                     (e.code == cv::Error::StsParseError ? " (" + e.func + ")" : ""));
  } catch (const std::exception&) {  // std::length_error on an empty key
    throw InputError("cannot parse the detector model " + path);
  }
  CheckInput(fs.isOpened(), "cannot read the detector model " + path);
  try {
    return ReadTrees(fs, path);
  } catch (const cv::Exception&) {  // a node of the wrong kind (a nested list, a map)
    throw InputError("detector model " + path + ": malformed tree");
  }
}

}  // namespace drogue
