// The dataset directory: DIR/calib.yaml (canonical calibration, camera/calibration_io.h),
// DIR/left/000000.png ..., DIR/right/000000.png ... (8-bit gray PNG, six-digit frame ids),
// and optionally DIR/groundtruth.csv (dataset/groundtruth.h).
#pragma once

#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "drogue/camera/stereo_rig.h"
#include "drogue/dataset/groundtruth.h"
#include "drogue/util/file.h"

namespace drogue {

// Writes a dataset into a temporary directory beside DIR (util/file.h): left/, right/ and
// calib.yaml on construction; groundtruth.csv (only if some frame had ground truth) at
// Finish, which then replaces DIR whole by it (no frame of a previous dataset stays). A
// writer destroyed without Finish leaves nothing. Throws InputError naming the path when
// something cannot be written.
class DatasetWriter {
 public:
  DatasetWriter(const std::string& dir, const StereoRig& rig);
  ~DatasetWriter();
  DatasetWriter(const DatasetWriter&) = delete;
  DatasetWriter& operator=(const DatasetWriter&) = delete;

  // Writes left/right as PNG (8-bit gray, rig.image_size) and keeps the ground truth row
  // (its frame field is set to `frame`).
  void Add(int frame, const cv::Mat& left, const cv::Mat& right,
           const std::optional<GroundTruthRow>& ground_truth);
  void Finish();

 private:
  AtomicOutput output_;
  std::string dir_;  // the temporary directory written
  StereoRig rig_;
  std::vector<GroundTruthRow> rows_;
  bool finished_ = false;
};

// Reads a dataset.
class Dataset {
 public:
  // Throws InputError for a missing directory, calib.yaml, left/ or right/, a bad
  // calibration or a bad groundtruth.csv. Frames missing on one side are not errors here
  // (see Load).
  static Dataset Open(const std::string& dir);

  struct Frame {
    int id = 0;
    cv::Mat left, right;             // CV_8UC1, rig().image_size
    std::string error;               // non-empty if a file is missing, unreadable, empty or
                                     // of the wrong size (then left/right may be empty)
    std::optional<long long> timestamp_ns;  // of a recording that has them (EuRoC)
    // When a live source delivered the frame (pipeline/realtime.h), for its latency.
    std::optional<std::chrono::steady_clock::time_point> captured;
  };

  const std::string& dir() const { return dir_; }
  const StereoRig& rig() const { return rig_; }
  int num_frames() const { return static_cast<int>(frame_ids_.size()); }
  // Sorted ids of the frames present in left/ or right/ (file names NNNNNN.png).
  const std::vector<int>& frame_ids() const { return frame_ids_; }
  // Non-empty when left/ and right/ hold different frames: their counts and the first ids
  // present on one side only.
  const std::string& pairing_message() const { return pairing_message_; }
  // Loads both images of a frame; never throws for a bad or missing file.
  Frame Load(int id) const;
  // Empty without groundtruth.csv.
  const std::vector<GroundTruthRow>& ground_truth() const { return ground_truth_; }
  std::optional<GroundTruthRow> GroundTruthFor(int id) const;

 private:
  std::string dir_;
  StereoRig rig_;
  std::vector<int> frame_ids_;
  std::string pairing_message_;
  std::vector<GroundTruthRow> ground_truth_;
};

// DIR/SIDE/NNNNNN.png, SIDE = "left" or "right".
std::string FramePath(const std::string& dir, const std::string& side, int id);

// Loads the images of frame `id` from two files, checked against the rig's image size; never
// throws: a missing, unreadable or wrong-sized file is named in frame.error.
Dataset::Frame LoadFramePair(int id, const std::string& left_path, const std::string& right_path,
                             const StereoRig& rig);

}  // namespace drogue
