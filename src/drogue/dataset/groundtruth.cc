#include "drogue/dataset/groundtruth.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <fstream>
#include <sstream>

#include "drogue/util/error.h"
#include "drogue/util/file.h"
#include "drogue/util/parse_number.h"

namespace drogue {
namespace {
constexpr const char* kHeader = "frame,u,v,X,Y,Z,ax,ay,az";
constexpr const char* kColumns[9] = {"frame", "u", "v", "X", "Y", "Z", "ax", "ay", "az"};
// The axis is written with 9 decimals, so a unit axis reads back well within this.
constexpr double kAxisNormTolerance = 1e-6;
// The largest magnitude of a value (px, mm), as for results (results.h): far beyond any real
// one, and small enough that the metrics' sums of squares stay finite.
constexpr double kMaxMagnitude = 1e9;
}  // namespace

void WriteGroundTruth(const std::vector<GroundTruthRow>& rows, const std::string& path) {
  std::FILE* file = std::fopen(path.c_str(), "w");
  CheckInput(file != nullptr, path + ": cannot write ground truth");
  std::fprintf(file, "%s\n", kHeader);
  for (const GroundTruthRow& r : rows) {
    std::fprintf(file, "%d,%.6f,%.6f,%.6f,%.6f,%.6f,%.9f,%.9f,%.9f\n", r.frame, r.center_px.x,
                 r.center_px.y, r.center_in_left_mm.x, r.center_in_left_mm.y,
                 r.center_in_left_mm.z, r.axis_in_left[0], r.axis_in_left[1], r.axis_in_left[2]);
  }
  const bool ok = std::fclose(file) == 0;
  CheckInput(ok, path + ": cannot write ground truth");
}

std::vector<GroundTruthRow> ReadGroundTruth(const std::string& path) {
  CheckRegularFile(path, "ground truth file");
  std::ifstream in(path);
  CheckInput(in.good(), path + ": cannot open ground truth");
  std::string line;
  CheckInput(std::getline(in, line) && line.substr(0, line.find_last_not_of("\r") + 1) == kHeader,
             path + ": line 1: header must be " + std::string(kHeader));
  std::vector<GroundTruthRow> rows;
  int line_number = 1;
  while (std::getline(in, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const std::string where = path + ": line " + std::to_string(line_number) + ": ";
    std::vector<std::string> fields;
    std::stringstream text(line);
    for (std::string field; std::getline(text, field, ',');) fields.push_back(field);
    CheckInput(fields.size() == 9, where + "expected 9 fields, found " +
                                       std::to_string(fields.size()));
    double values[9];
    for (int i = 0; i < 9; ++i) {
      values[i] = ParseDouble(fields[i], where + kColumns[i], -kMaxMagnitude, kMaxMagnitude);
    }
    const cv::Vec3d axis(values[6], values[7], values[8]);
    CheckInput(std::abs(cv::norm(axis) - 1) <= kAxisNormTolerance,
               where + "axis (ax,ay,az) must be a unit vector");
    GroundTruthRow r;
    r.frame = static_cast<int>(
        ParseInt(fields[0], 0, std::numeric_limits<int>::max(), where + kColumns[0]));
    r.center_px = {values[1], values[2]};
    r.center_in_left_mm = {values[3], values[4], values[5]};
    r.axis_in_left = {values[6], values[7], values[8]};
    rows.push_back(r);
  }
  return rows;
}

}  // namespace drogue
