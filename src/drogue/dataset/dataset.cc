#include "drogue/dataset/dataset.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <future>
#include <iterator>
#include <set>

#include <opencv2/imgcodecs.hpp>

#include "drogue/camera/calibration_import.h"
#include "drogue/camera/calibration_io.h"
#include "drogue/util/image_io.h"
#include "drogue/util/error.h"

namespace drogue {
namespace fs = std::filesystem;
namespace {

// Frame ids of the files NNNNNN.png in `dir` (other files are ignored).
std::set<int> FrameIdsIn(const fs::path& dir) {
  std::set<int> ids;
  std::error_code error;
  for (const auto& entry : fs::directory_iterator(dir, error)) {
    const std::string name = entry.path().filename().string();
    if (name.size() != 10 || name.substr(6) != ".png") continue;
    if (!std::all_of(name.begin(), name.begin() + 6, [](char c) { return c >= '0' && c <= '9'; })) {
      continue;
    }
    ids.insert(std::stoi(name.substr(0, 6)));
  }
  return ids;
}

void WritePng(const std::string& path, const cv::Mat& image, const StereoRig& rig) {
  CheckInput(image.type() == CV_8UC1, path + ": image must be 8-bit gray (CV_8UC1)");
  CheckImageSize(rig, image.size(), path);
  bool ok = false;
  try {
    ok = cv::imwrite(path, image, {cv::IMWRITE_PNG_COMPRESSION, 1});
  } catch (const cv::Exception&) {
    ok = false;
  }
  CheckInput(ok, path + ": cannot write image");
}

}  // namespace

std::string FramePath(const std::string& dir, const std::string& side, int id) {
  char name[32];
  std::snprintf(name, sizeof(name), "%06d.png", id);
  return (fs::path(dir) / side / name).string();
}

// The rig is checked before the temporary directory is created.
DatasetWriter::DatasetWriter(const std::string& dir, const StereoRig& rig)
    : output_((rig.Check(), dir), true), dir_(output_.temp_path()), rig_(rig) {
  for (const char* sub : {"left", "right"}) {
    CheckInput(fs::create_directory(fs::path(dir_) / sub),
               (fs::path(dir_) / sub).string() + ": cannot create directory");
  }
  WriteStereoRig(rig_, (fs::path(dir_) / "calib.yaml").string());
}

DatasetWriter::~DatasetWriter() = default;

void DatasetWriter::Add(int frame, const cv::Mat& left, const cv::Mat& right,
                        const std::optional<GroundTruthRow>& ground_truth) {
  CheckInput(frame >= 0 && frame <= 999999, dir_ + ": frame id must be in [0, 999999]");
  WritePng(FramePath(dir_, "left", frame), left, rig_);
  WritePng(FramePath(dir_, "right", frame), right, rig_);
  if (ground_truth) {
    GroundTruthRow row = *ground_truth;
    row.frame = frame;
    rows_.push_back(row);
  }
}

void DatasetWriter::Finish() {
  if (finished_) return;
  finished_ = true;
  if (!rows_.empty()) WriteGroundTruth(rows_, (fs::path(dir_) / "groundtruth.csv").string());
  output_.Commit();
}

Dataset Dataset::Open(const std::string& dir) {
  CheckInput(fs::is_directory(dir), dir + ": dataset directory not found");
  const std::string calib = (fs::path(dir) / "calib.yaml").string();
  CheckInput(fs::exists(calib), calib + ": calibration file not found");
  Dataset dataset;
  dataset.dir_ = dir;
  dataset.rig_ = LoadAnyCalibration(calib);
  for (const char* side : {"left", "right"}) {
    const fs::path folder = fs::path(dir) / side;
    CheckInput(fs::is_directory(folder), folder.string() + ": no such folder of the dataset");
  }
  const std::set<int> left = FrameIdsIn(fs::path(dir) / "left");
  const std::set<int> right = FrameIdsIn(fs::path(dir) / "right");
  std::set<int> ids = left;
  ids.insert(right.begin(), right.end());
  dataset.frame_ids_.assign(ids.begin(), ids.end());
  std::vector<int> unpaired;
  std::set_symmetric_difference(left.begin(), left.end(), right.begin(), right.end(),
                                std::back_inserter(unpaired));
  if (!unpaired.empty()) {
    constexpr std::size_t kListed = 5;
    std::string listed;
    for (std::size_t i = 0; i < std::min(unpaired.size(), kListed); ++i) {
      listed += (i ? ", " : "") + std::to_string(unpaired[i]);
    }
    dataset.pairing_message_ =
        dir + ": left/ has " + std::to_string(left.size()) + " frames, right/ " +
        std::to_string(right.size()) + "; " + std::to_string(unpaired.size()) +
        " frame(s) on one side only (" + listed + (unpaired.size() > kListed ? ", ..." : "") +
        ") will be lost";
  }
  const std::string truth = (fs::path(dir) / "groundtruth.csv").string();
  if (fs::exists(truth)) dataset.ground_truth_ = ReadGroundTruth(truth);
  return dataset;
}

Dataset::Frame Dataset::Load(int id) const {
  return LoadFramePair(id, FramePath(dir_, "left", id), FramePath(dir_, "right", id), rig_);
}

Dataset::Frame LoadFramePair(int id, const std::string& left_path, const std::string& right_path,
                             const StereoRig& rig) {
  // The error of one image, "" when it was read into `image`.
  const auto load = [&rig](const std::string& path, cv::Mat& image) -> std::string {
    if (!fs::exists(path)) return path + ": missing";
    try {
      image = ReadGrayImage(path);
      CheckImageSize(rig, image.size(), path);
      return "";
    } catch (const InputError& e) {  // reported in the frame, not thrown: the run goes on
      image.release();
      return e.what();
    }
  };
  Dataset::Frame frame;
  frame.id = id;
  // The two decodes run in parallel: on more than one core a pair is read in about the time
  // of one image.
  std::future<std::string> right_error =
      std::async(std::launch::async, load, std::cref(right_path), std::ref(frame.right));
  const std::string left_error = load(left_path, frame.left);
  for (const std::string& error : {left_error, right_error.get()}) {
    if (!error.empty()) frame.error += (frame.error.empty() ? "" : "; ") + error;
  }
  return frame;
}

std::optional<GroundTruthRow> Dataset::GroundTruthFor(int id) const {
  for (const GroundTruthRow& row : ground_truth_) {
    if (row.frame == id) return row;
  }
  return std::nullopt;
}

}  // namespace drogue
