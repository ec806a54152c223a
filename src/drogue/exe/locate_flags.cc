#include "drogue/exe/locate_flags.h"

#include <algorithm>
#include <string_view>
#include <vector>

#include "drogue/center/estimator.h"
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
  cmd.add_option("--method", options.method, "Center method: " + methods)
      ->check(CLI::Validator(
          [methods](std::string& name) -> std::string {
            const std::vector<std::string> names = CenterMethodNames();
            if (std::find(names.begin(), names.end(), name) != names.end()) return "";
            return "expected one of " + methods + ", got '" + name + "'";
          },
          "METHOD"))
      ->capture_default_str();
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
  // Four strict decimal numbers (util/parse_number.h) separated by commas, nothing else.
  const std::string expected = "--box '" + text + "': expected x,y,w,h (four decimal numbers)";
  std::vector<std::string_view> fields;
  for (std::size_t begin = 0;;) {
    const std::size_t comma = text.find(',', begin);
    fields.push_back(std::string_view(text).substr(begin, comma - begin));
    if (comma == std::string::npos) break;
    begin = comma + 1;
  }
  CheckInput(fields.size() == 4, expected);
  double v[4];
  for (int i = 0; i < 4; ++i) {
    try {
      v[i] = ParseDouble(fields[i], "--box");
    } catch (const InputError&) {
      throw InputError(expected);
    }
  }
  const cv::Rect2d box(v[0], v[1], v[2], v[3]);
  CheckBox(box, image_size, min_size_px, "--box '" + text + "'");
  return box;
}

}  // namespace drogue
