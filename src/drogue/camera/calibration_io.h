// Reading and writing the canonical calibration file.
//
// Canonical format: OpenCV FileStorage YAML with keys image_width, image_height (ints),
// K1, D1, K2, D2, R, T (matrices; D 1x5 or 5x1 k1 k2 p1 p2 k3, T 3x1 in mm), with the
// convention X_right = R * X_left + T of stereo_rig.h.
#pragma once

#include <string>

#include <opencv2/core/persistence.hpp>

#include "drogue/camera/stereo_rig.h"

namespace drogue {

// Reads and checks a canonical calibration file. Throws InputError naming the file and the
// problem (unreadable, missing key, wrong matrix size, non-finite value, bad rig).
StereoRig ReadStereoRig(const std::string& path);

// Opens an OpenCV FileStorage file (a `kind` file: "calibration", "scenario") for reading.
// Throws InputError naming the file if it cannot be opened or parsed (with OpenCV's line
// number), or if it holds an integer that FileStorage would misread: OpenCV parses integers
// with strtol in base 0 and casts them to int, so 0x4c2 would be hexadecimal, 012 octal and
// 99999999999 would wrap; every integer must be decimal, without a leading zero, and fit
// an int. A YAML file must be one document whose top level is a map of keys at column 1
// (the layouts OpenCV's parser loops on or cannot look keys up in are refused, naming the
// line).
cv::FileStorage OpenFileStorage(const std::string& path, const std::string& kind);

// The matrix under `key` of a FileStorage file, any shape, as CV_64F: the one matrix reader of
// the canonical format and of the importers (calibration_import.h). Throws InputError naming
// `path` and `key` for a missing key, a value that is not a single-channel matrix or a
// non-finite entry.
cv::Mat ReadStorageMatrix(const cv::FileStorage& fs, const std::string& path,
                          const std::string& key);

// Writes the canonical file. Throws InputError if the file cannot be written.
void WriteStereoRig(const StereoRig& rig, const std::string& path);

// Throws InputError naming `what` unless `image_size` is the rig's image size.
void CheckImageSize(const StereoRig& rig, cv::Size image_size, const std::string& what);

}  // namespace drogue
