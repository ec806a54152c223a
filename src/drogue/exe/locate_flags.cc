#include "drogue/exe/locate_flags.h"

#include <sstream>

#include "drogue/exe/flag_checks.h"
#include "drogue/util/error.h"
#include "drogue/util/parse_number.h"

namespace drogue {
namespace {

// Upper limits of the flags: far beyond any useful value, low enough to keep a run bounded.
constexpr long long kMaxFeatures = 1000000;
constexpr double kMaxDepthMm = 1e6;
constexpr long long kMaxGridFactor = 64;

}  // namespace

void LocateFlags::Add(CLI::App& cmd) {
  std::string methods;
  for (const std::string& name : CenterMethodNames()) methods += (methods.empty() ? "" : ", ") + name;
  cmd.add_option("--method", options.method, "Center method: " + methods)->capture_default_str();
  cmd.add_option("--features", options.match.num_features, "ORB features per ROI")
      ->check(IntegerIn(1, kMaxFeatures))
      ->capture_default_str();
  cmd.add_option("--fast-threshold", options.match.fast_threshold,
                 "FAST corner threshold of the ORB keypoints, gray levels")
      ->check(IntegerIn(1, 254))
      ->capture_default_str();
  cmd.add_option_function<std::string>(
         "--threshold",
         [this](const std::string& t) { options.segmentation.SetThreshold(t, "--threshold"); },
         "Segmentation threshold t of the ring cone: otsu (default), none, or a gray level");
  cmd.add_option("--min-depth", options.roi.min_depth_mm, "Nearest drogue depth searched, mm")
      ->check(NumberIn(1, kMaxDepthMm))
      ->capture_default_str();
  cmd.add_option("--max-depth", options.roi.max_depth_mm, "Farthest drogue depth searched, mm")
      ->check(NumberIn(1, kMaxDepthMm))
      ->capture_default_str();
  cmd.add_option("--grid", options.depth.grid_factor,
                 "Pixels per depth-map cell (the paper's eq. 2 factor)")
      ->check(IntegerIn(1, kMaxGridFactor))
      ->capture_default_str();
  cmd.add_flag("!--no-compensation", options.compensate,
               "Use the box as it is (no expansion by resize_scale x grid)");
}

LocateOptions LocateFlags::ToOptions() const {
  CheckInput(options.roi.max_depth_mm > options.roi.min_depth_mm,
             "--max-depth must exceed --min-depth");
  options.Check();
  return options;
}

cv::Rect2d ParseBox(const std::string& text, cv::Size image_size, double min_size_px) {
  std::stringstream in(text);
  double v[4];
  char comma = 0;
  const bool parsed = (in >> v[0] >> comma) && comma == ',' && (in >> v[1] >> comma) &&
                      comma == ',' && (in >> v[2] >> comma) && comma == ',' && (in >> v[3]) &&
                      (in >> std::ws).eof();
  CheckInput(parsed, "--box '" + text + "': expected x,y,w,h");
  const cv::Rect2d box(v[0], v[1], v[2], v[3]);
  CheckBox(box, image_size, min_size_px, "--box '" + text + "'");
  return box;
}

}  // namespace drogue
