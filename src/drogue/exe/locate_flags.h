// The flags shared by the subcommands that run the locate pipeline (locate, track), mapped
// onto LocateOptions.
#pragma once

#include <string>

#include <CLI/CLI.hpp>
#include <opencv2/core.hpp>

#include "drogue/pipeline/locator.h"

namespace drogue {

struct LocateFlags {
  LocateOptions options;

  // Adds --method, --features, --min-depth, --max-depth, --grid, --no-compensation.
  void Add(CLI::App& cmd);
  // The options, checked.
  LocateOptions ToOptions() const;
};

// Parses "x,y,w,h" (px; four decimal numbers as util/parse_number.h reads them) and checks it lies in an image of `image_size` with w and h at
// least `min_size_px`. Throws InputError naming the problem.
cv::Rect2d ParseBox(const std::string& text, cv::Size image_size, double min_size_px);

}  // namespace drogue
