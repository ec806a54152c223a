// Ground truth of a dataset: DIR/groundtruth.csv, header `frame,u,v,X,Y,Z,ax,ay,az`.
//
// u, v: the drogue's center point (coupling center on the axis) in raw left-image pixels;
// X, Y, Z: that point in the left camera frame, mm; ax, ay, az: the unit drogue axis,
// pointing from the rim plane into the drogue (conventions of camera/stereo_rig.h).
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace drogue {

struct GroundTruthRow {
  int frame = 0;
  cv::Point2d center_px;
  cv::Point3d center_in_left_mm;
  cv::Vec3d axis_in_left;
};

// Writes all rows with 6 decimals (0.000001 px). Throws InputError if unwritable.
void WriteGroundTruth(const std::vector<GroundTruthRow>& rows, const std::string& path);

// Reads the file (blank lines skipped, CRLF line ends accepted); throws InputError naming
// the file, line and column for a wrong header, a line with the wrong number of fields, a
// field that is not a decimal number of magnitude <= 1e9 (ParseDouble), a frame that is not
// an integer in 0..INT_MAX, or an axis that is not a unit vector (within 1e-6).
std::vector<GroundTruthRow> ReadGroundTruth(const std::string& path);

}  // namespace drogue
