// A correspondence between two images, the unit the match module hands to depth/.
//
// Pixel convention of camera/stereo_rig.h: integer coordinates are pixel centers.
#pragma once

#include <opencv2/core.hpp>

namespace drogue {

struct PointMatch {
  cv::Point2d point1_px;  // in image 1 (the left image of a stereo pair)
  cv::Point2d point2_px;  // in image 2 (the right image)
};

}  // namespace drogue
