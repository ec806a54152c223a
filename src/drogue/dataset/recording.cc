#include "drogue/dataset/recording.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>

#include "drogue/camera/chessboard_calibration.h"
#include "drogue/util/error.h"
#include "drogue/util/file.h"
#include "drogue/util/parse_number.h"

namespace drogue {
namespace fs = std::filesystem;
namespace {

fs::path CameraDir(const std::string& dir, int camera) {
  return fs::path(dir) / "mav0" / ("cam" + std::to_string(camera));
}

// Image paths of one camera's data.csv by timestamp.
std::map<long long, std::string> ReadDataCsv(const fs::path& camera_dir) {
  const std::string path = (camera_dir / "data.csv").string();
  CheckRegularFile(path, "EuRoC data.csv");
  std::ifstream in(path);
  CheckInput(in.good(), path + ": cannot open");
  std::map<long long, std::string> images;
  int number = 0;
  for (std::string line; std::getline(in, line);) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    const std::string where = path + ": line " + std::to_string(number);
    const std::size_t comma = line.find(',');
    CheckInput(comma != std::string::npos && comma + 1 < line.size(),
               where + ": expected TIMESTAMP,FILENAME");
    const long long timestamp = ParseInt(line.substr(0, comma), 0,
                                         std::numeric_limits<long long>::max(), where + ": timestamp");
    const std::string name = line.substr(comma + 1);
    CheckInput(name.find_first_of(",/") == std::string::npos,
               where + ": '" + name + "' is not a file name in data/");
    CheckInput(images.emplace(timestamp, (camera_dir / "data" / name).string()).second,
               where + ": timestamp " + std::to_string(timestamp) + " listed twice");
  }
  CheckInput(!in.bad(), path + ": read error");
  return images;
}

}  // namespace

bool IsEurocRecording(const std::string& dir) {
  return fs::exists(CameraDir(dir, 0) / "data.csv");
}

Recording OpenEurocRecording(const std::string& dir) {
  const std::map<long long, std::string> left = ReadDataCsv(CameraDir(dir, 0));
  const std::map<long long, std::string> right = ReadDataCsv(CameraDir(dir, 1));
  Recording recording;
  std::vector<long long> unpaired;
  for (const auto& [timestamp, path] : left) {
    const auto partner = right.find(timestamp);
    if (partner == right.end()) {
      unpaired.push_back(timestamp);
    } else {
      recording.pairs.push_back({path, partner->second, timestamp});
    }
  }
  for (const auto& entry : right) {
    if (!left.count(entry.first)) unpaired.push_back(entry.first);
  }
  CheckInput(!recording.pairs.empty(),
             dir + ": no image of mav0/cam0 and mav0/cam1 has the same timestamp");
  if (!unpaired.empty()) {
    std::sort(unpaired.begin(), unpaired.end());
    constexpr std::size_t kListed = 3;
    std::string listed;
    for (std::size_t i = 0; i < std::min(unpaired.size(), kListed); ++i) {
      listed += (i ? ", " : "") + std::to_string(unpaired[i]);
    }
    recording.pairing_message =
        dir + ": cam0 has " + std::to_string(left.size()) + " images, cam1 " +
        std::to_string(right.size()) + "; " + std::to_string(unpaired.size()) +
        " without a partner at the same timestamp (" + listed +
        (unpaired.size() > kListed ? ", ..." : "") + " ns) are left out";
  }
  return recording;
}

Recording GlobRecording(const std::string& left_glob, const std::string& right_glob) {
  const std::vector<std::string> left = GlobSorted(left_glob);
  const std::vector<std::string> right = GlobSorted(right_glob);
  CheckInput(!left.empty(), "--left-glob '" + left_glob + "': no file matches");
  CheckInput(!right.empty(), "--right-glob '" + right_glob + "': no file matches");
  Recording recording;
  for (std::size_t i = 0; i < std::min(left.size(), right.size()); ++i) {
    recording.pairs.push_back({left[i], right[i], std::nullopt});
  }
  if (left.size() != right.size()) {
    recording.pairing_message = "--left-glob matches " + std::to_string(left.size()) +
                                " files, --right-glob " + std::to_string(right.size()) +
                                ": the pairs (by sorted name) stop at " +
                                std::to_string(recording.pairs.size());
  }
  return recording;
}

}  // namespace drogue
