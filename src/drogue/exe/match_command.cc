// `drogue match IMG1 IMG2 [--rectified] [--features N] [--no-gms] [--min-disparity D]
// [--max-disparity D]`: ORB + GMS matches between two images, one JSON object per match.
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "drogue/camera/stereo_rig.h"
#include "drogue/util/image_io.h"
#include "drogue/exe/commands.h"
#include "drogue/exe/flag_checks.h"
#include "drogue/match/feature_match.h"
#include "drogue/match/rectified_filter.h"
#include "drogue/util/error.h"

namespace drogue {
namespace {

struct MatchArgs {
  std::string image1_path;
  std::string image2_path;
  bool rectified = false;
  bool no_gms = false;
  FeatureMatchOptions match;
  RectifiedFilterOptions filter;
};

void PrintMatches(const std::vector<PointMatch>& matches) {
  for (const PointMatch& m : matches) {
    const nlohmann::ordered_json line = {
        {"x1", m.point1_px.x}, {"y1", m.point1_px.y}, {"x2", m.point2_px.x}, {"y2", m.point2_px.y}};
    std::cout << line.dump() << "\n";
  }
}

void RunMatch(MatchArgs args) {
  args.match.use_gms = !args.no_gms;
  if (args.rectified) args.match.row_band_px = args.filter.max_row_difference_px;
  CheckInput(args.filter.max_disparity_px >= args.filter.min_disparity_px,
             "--max-disparity must be >= --min-disparity");
  args.match.Check();
  args.filter.Check();
  const cv::Mat image1 = ReadGrayImage(args.image1_path);
  const cv::Mat image2 = ReadGrayImage(args.image2_path);
  const FeatureMatchResult matched = MatchFeatures(args.match, image1, image2);
  std::fprintf(stderr,
               "drogue match: keypoints %d / %d, putative %d, GMS inliers %d "
               "(ORB %.1f ms, matching %.1f ms, GMS %.2f ms)\n",
               matched.num_keypoints1, matched.num_keypoints2, matched.num_putative,
               matched.num_gms_inliers, matched.orb_ms, matched.matching_ms, matched.gms_ms);
  if (!matched.success) {
    std::fprintf(stderr, "drogue match: %s\n", matched.message.c_str());
    return;
  }
  if (!args.rectified) {
    PrintMatches(matched.matches);
    return;
  }
  const RectifiedFilterResult filtered =
      FilterRectifiedMatches(args.filter, image1, image2, matched.matches);
  std::fprintf(stderr, "drogue match: rows agree %d, disparity in range %d, sub-pixel refined %d\n",
               filtered.num_row_consistent, filtered.num_disparity_in_range, filtered.num_refined);
  if (!filtered.success) std::fprintf(stderr, "drogue match: %s\n", filtered.message.c_str());
  PrintMatches(filtered.matches);
}

}  // namespace

void AddMatchCommand(CLI::App& app) {
  auto args = std::make_shared<MatchArgs>();
  CLI::App* sub = app.add_subcommand(
      "match",
      "Matches features between two images (gray or color, read as gray): ORB keypoints, "
      "mutual nearest neighbours by Hamming distance, then grid-based motion statistics "
      "(GMS, the paper's section 2.2) to drop matches their neighbours do not support. With "
      "--rectified the images are taken as a rectified stereo pair (left, right): only "
      "keypoints on rows within --row-tolerance are matched, matches need a disparity "
      "x1 - x2 > 0 within [--min-disparity, --max-disparity], and x2 is refined to sub-pixel "
      "by ZNCC block matching along the row (y2 = y1 then). Prints one JSON object per "
      "match on stdout, {\"x1\":..,\"y1\":..,\"x2\":..,\"y2\":..} in pixels (pixel centers "
      "at integers), and the count after each filter and the timings on stderr.");
  sub->add_option("IMG1", args->image1_path, "First (left) image")->required();
  sub->add_option("IMG2", args->image2_path, "Second (right) image")->required();
  sub->add_flag("--rectified", args->rectified,
                "Treat the images as a rectified stereo pair (row band, disparity range, "
                "sub-pixel disparity)");
  sub->add_option("--features", args->match.num_features, "Most ORB keypoints per image")
      ->check(IntegerIn(1, 1000000))
      ->capture_default_str();
  sub->add_flag("--no-gms", args->no_gms, "Keep every nearest-neighbour match (no GMS)");
  sub->add_option("--min-disparity", args->filter.min_disparity_px,
                  "Smallest disparity x1 - x2 kept with --rectified, px")
      ->check(NumberIn(0, kMaxImageSidePx))
      ->capture_default_str();
  sub->add_option("--max-disparity", args->filter.max_disparity_px,
                  "Largest disparity x1 - x2 kept with --rectified, px")
      ->check(NumberIn(0, kMaxImageSidePx))
      ->capture_default_str();
  sub->add_option("--row-tolerance", args->filter.max_row_difference_px,
                  "Largest |y1 - y2| with --rectified, px")
      ->check(NumberIn(0, kMaxImageSidePx))
      ->capture_default_str();
  sub->callback([args] { RunMatch(*args); });
}

}  // namespace drogue
