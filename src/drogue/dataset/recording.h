// Stereo recordings in other layouts than the dataset directory (dataset.h): the EuRoC/ASL
// layout and two shell patterns of images.
//
// EuRoC/ASL (the MAV datasets of ETH Zurich's ASL and what its tools write):
//   DIR/mav0/cam0/data.csv, DIR/mav0/cam0/data/TIMESTAMP.png (left),
//   DIR/mav0/cam1/data.csv, DIR/mav0/cam1/data/TIMESTAMP.png (right),
// each data.csv a header line starting with '#' ("#timestamp [ns],filename") and lines
// "TIMESTAMP,FILENAME", TIMESTAMP a non-negative integer in nanoseconds, FILENAME relative
// to the data/ folder. A left and a right image form a pair when their timestamps are equal
// (the cameras are triggered together); images without a partner are left out and counted
// in the pairing message.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace drogue {

struct ImagePair {
  std::string left_path, right_path;
  std::optional<long long> timestamp_ns;
};

struct Recording {
  std::vector<ImagePair> pairs;  // frame id = index
  std::string pairing_message;   // non-empty when images were left without a partner
};

// True when DIR/mav0/cam0/data.csv exists.
bool IsEurocRecording(const std::string& dir);

// The pairs of an EuRoC/ASL recording, in timestamp order. Throws InputError naming the file
// and line for a missing or malformed data.csv, a timestamp listed twice, or no pair at all.
Recording OpenEurocRecording(const std::string& dir);

// The files matching two shell patterns, each sorted by name, paired in that order (without
// timestamps). Throws InputError naming the flag for a pattern without match; different
// counts are reported in the pairing message (the extra files are left out).
Recording GlobRecording(const std::string& left_glob, const std::string& right_glob);

}  // namespace drogue
