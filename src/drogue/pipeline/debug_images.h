// Pictures of one located frame for `drogue locate --debug DIR`, like the paper's Fig. 3
// (depth map) and Fig. 4 (midline depth scatter with its fitted double Gaussian).
#pragma once

#include <string>

#include "drogue/pipeline/locator.h"

namespace drogue {

// Writes into `dir` (created): roi_left.png, roi_right.png (rectified ROI pair), mask.png
// (segmentation), matches.png (surviving matches, ROI pair side by side), depth.png (depth
// map, color: near = red, far = blue, black = no point), profile_horizontal.png and
// profile_vertical.png (midline samples, the fitted double Gaussian, the ring edges in red,
// the center in green). Writes what the frame got as far as. Throws InputError naming the
// path if it cannot write.
void WriteDebugImages(const std::string& dir, const LocateResult& located);

}  // namespace drogue
