#include "drogue/dataset/results.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include <nlohmann/json.hpp>

#include "drogue/util/error.h"

namespace drogue {
namespace {

// ordered_json keeps timing_ms in pipeline order.
using Json = nlohmann::ordered_json;

constexpr double kAxisNormTolerance = 1e-6;
// The largest magnitude the reader accepts for a number (px, mm, ms, confidence): far beyond
// any real value, and small enough that sums of squares in the metrics stay finite.
constexpr double kMaxReadMagnitude = 1e9;

bool AllFinite(std::initializer_list<double> values) {
  for (double v : values) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

// The rules shared by the writer and the reader (see ToJsonLine in the header).
void CheckFrameResult(const FrameResult& r) {
  CheckInput(r.frame >= 0, "frame " + std::to_string(r.frame) + ": frame must be >= 0");
  CheckInput(!r.timestamp_ns || *r.timestamp_ns >= 0,
             "frame " + std::to_string(r.frame) + ": timestamp_ns must be >= 0");
  const std::string where = "frame " + std::to_string(r.frame) + ": ";
  if (r.ok) {
    CheckInput(r.center_px.has_value(), where + "status ok without center_px");
  } else {
    CheckInput(!r.center_px && !r.center_in_left_mm && !r.axis_in_left,
               where + "a lost frame must carry no center_px, center_mm or axis");
  }
  if (r.center_px) {
    CheckInput(AllFinite({r.center_px->x, r.center_px->y}), where + "non-finite center_px");
  }
  if (r.center_in_left_mm) {
    const cv::Point3d& p = *r.center_in_left_mm;
    CheckInput(AllFinite({p.x, p.y, p.z}), where + "non-finite center_mm");
  }
  if (r.axis_in_left) {
    const cv::Vec3d& a = *r.axis_in_left;
    CheckInput(AllFinite({a[0], a[1], a[2]}), where + "non-finite axis");
    CheckInput(std::abs(cv::norm(a) - 1) <= kAxisNormTolerance, where + "axis is not unit");
  }
  if (r.box_px) {
    const cv::Rect2d& b = *r.box_px;
    CheckInput(AllFinite({b.x, b.y, b.width, b.height}), where + "non-finite box");
    CheckInput(b.width >= 0 && b.height >= 0, where + "negative box size");
  }
  if (r.confidence) {
    CheckInput(std::isfinite(*r.confidence) && *r.confidence >= 0 && *r.confidence <= 1,
               where + "confidence must be in [0,1]");
  }
  if (r.sigma_px) {
    CheckInput(std::isfinite(*r.sigma_px) && *r.sigma_px >= 0,
               where + "sigma_px must be finite and >= 0");
  }
  if (r.latency_ms) {
    CheckInput(std::isfinite(*r.latency_ms) && *r.latency_ms >= 0,
               where + "latency_ms must be finite and >= 0");
  }
  for (const auto& [stage, ms] : r.timing_ms) {
    CheckInput(std::isfinite(ms) && ms >= 0,
               where + "timing_ms." + stage + " must be finite and >= 0");
  }
}

const Json& Require(const Json& j, const char* key) {
  CheckInput(j.contains(key), std::string("missing \"") + key + "\"");
  return j.at(key);
}

double Number(const Json& value, const std::string& key) {
  CheckInput(value.is_number(), "\"" + key + "\" must be a number");
  const double number = value.get<double>();
  CheckInput(std::abs(number) <= kMaxReadMagnitude,
             "\"" + key + "\" must be at most 1e9 in magnitude");
  return number;
}

std::string String(const Json& value, const char* key) {
  CheckInput(value.is_string(), std::string("\"") + key + "\" must be a string");
  return value.get<std::string>();
}

// The optional array `key` of `size` numbers, or empty if absent.
std::vector<double> OptionalArray(const Json& j, const char* key, std::size_t size) {
  if (!j.contains(key)) return {};
  const Json& a = j.at(key);
  CheckInput(a.is_array() && a.size() == size, std::string("\"") + key + "\" must be an array of " +
                                                   std::to_string(size) + " numbers");
  std::vector<double> values;
  for (const Json& v : a) values.push_back(Number(v, key));
  return values;
}

}  // namespace

std::string ToJsonLine(const FrameResult& r) {
  CheckFrameResult(r);
  Json j;
  j["frame"] = r.frame;
  if (r.timestamp_ns) j["timestamp_ns"] = *r.timestamp_ns;
  j["status"] = r.ok ? "ok" : "lost";
  if (r.center_px) j["center_px"] = {r.center_px->x, r.center_px->y};
  if (r.center_in_left_mm) {
    const cv::Point3d& p = *r.center_in_left_mm;
    j["center_mm"] = {p.x, p.y, p.z};
  }
  if (r.axis_in_left) {
    const cv::Vec3d& a = *r.axis_in_left;
    j["axis"] = {a[0], a[1], a[2]};
  }
  if (r.box_px) {
    const cv::Rect2d& b = *r.box_px;
    j["box"] = {b.x, b.y, b.width, b.height};
  }
  if (r.confidence) j["confidence"] = *r.confidence;
  if (r.sigma_px) j["sigma_px"] = *r.sigma_px;
  if (r.latency_ms) j["latency_ms"] = *r.latency_ms;
  if (!r.method.empty()) j["method"] = r.method;
  if (!r.timing_ms.empty()) {
    j["timing_ms"] = Json::object();
    for (const auto& [stage, ms] : r.timing_ms) j["timing_ms"][stage] = ms;
  }
  if (!r.message.empty()) j["message"] = r.message;
  return j.dump(-1, ' ', false, Json::error_handler_t::replace);
}

FrameResult ParseJsonLine(const std::string& line) {
  Json j;
  try {
    j = Json::parse(line);
  } catch (const Json::exception& e) {  // parse_error, or out_of_range for 1e999
    throw InputError(std::string("not JSON: ") + e.what());
  }
  CheckInput(j.is_object(), "not a JSON object");
  FrameResult r;
  const Json& frame = Require(j, "frame");
  CheckInput(frame.is_number_integer() && frame.get<long long>() >= 0 &&
                 frame.get<long long>() <= std::numeric_limits<int>::max(),
             "\"frame\" must be a non-negative integer");
  r.frame = frame.get<int>();
  if (j.contains("timestamp_ns")) {
    const Json& t = j.at("timestamp_ns");
    CheckInput(t.is_number_integer() && t.get<long long>() >= 0,
               "\"timestamp_ns\" must be a non-negative integer");
    r.timestamp_ns = t.get<long long>();
  }
  const std::string status = String(Require(j, "status"), "status");
  CheckInput(status == "ok" || status == "lost",
             "\"status\" must be \"ok\" or \"lost\", not \"" + status + "\"");
  r.ok = status == "ok";
  if (auto v = OptionalArray(j, "center_px", 2); !v.empty()) r.center_px = cv::Point2d(v[0], v[1]);
  if (auto v = OptionalArray(j, "center_mm", 3); !v.empty()) {
    r.center_in_left_mm = cv::Point3d(v[0], v[1], v[2]);
  }
  if (auto v = OptionalArray(j, "axis", 3); !v.empty())
    r.axis_in_left = cv::Vec3d(v[0], v[1], v[2]);
  if (auto v = OptionalArray(j, "box", 4); !v.empty())
    r.box_px = cv::Rect2d(v[0], v[1], v[2], v[3]);
  if (j.contains("confidence")) r.confidence = Number(j.at("confidence"), "confidence");
  if (j.contains("sigma_px")) r.sigma_px = Number(j.at("sigma_px"), "sigma_px");
  if (j.contains("latency_ms")) r.latency_ms = Number(j.at("latency_ms"), "latency_ms");
  if (j.contains("method")) {
    r.method = String(j.at("method"), "method");
    CheckInput(!r.method.empty(), "\"method\" must not be empty");
  }
  if (j.contains("timing_ms")) {
    const Json& timing = j.at("timing_ms");
    CheckInput(timing.is_object(), "\"timing_ms\" must be an object");
    for (const auto& [stage, ms] : timing.items()) {
      r.timing_ms.emplace_back(stage, Number(ms, "timing_ms." + stage));
    }
  }
  if (j.contains("message")) r.message = String(j.at("message"), "message");
  CheckFrameResult(r);
  return r;
}

ResultsWriter::ResultsWriter(const std::string& path_or_dash)
    : path_(path_or_dash == "-" ? "stdout" : path_or_dash), file_(stdout) {
  if (path_or_dash == "-") return;
  output_.emplace(path_or_dash, false);
  file_ = std::fopen(output_->temp_path().c_str(), "w");
  CheckInput(file_ != nullptr, path_ + ": cannot open results file for writing");
}

ResultsWriter::~ResultsWriter() {
  if (file_ != stdout && file_ != nullptr) std::fclose(file_);
}

void ResultsWriter::Commit() {
  if (!output_) return;
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  CheckInput(closed, path_ + ": cannot write results");
  output_->Commit();
}

void ResultsWriter::Write(const FrameResult& result) {
  CheckInput(file_ != nullptr, path_ + ": results already committed");
  const std::string line = ToJsonLine(result) + "\n";
  const bool written = std::fputs(line.c_str(), file_) >= 0 && std::fflush(file_) == 0;
  CheckInput(written, path_ + ": cannot write results");
}

std::vector<FrameResult> ReadResults(const std::string& path, ReadReport* report) {
  CheckRegularFile(path, "results file");
  std::ifstream in(path);
  CheckInput(in.good(), path + ": cannot open results file");
  const std::string default_method = std::filesystem::path(path).stem().string();
  std::vector<FrameResult> results;
  std::string line;
  for (int line_number = 1; std::getline(in, line); ++line_number) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    if (report) ++report->lines;
    try {
      results.push_back(ParseJsonLine(line));
      if (results.back().method.empty()) results.back().method = default_method;
    } catch (const InputError& e) {
      if (!report)
        throw InputError(path + ": line " + std::to_string(line_number) + ": " + e.what());
      report->malformed.push_back({line_number, e.what()});
    }
  }
  CheckInput(!in.bad(), path + ": read error");
  return results;
}

}  // namespace drogue
