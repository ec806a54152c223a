// Per-frame results of the pipeline as JSON lines: one JSON object per frame on a line,
//
//   {"frame":0,"timestamp_ns":t,"status":"ok","center_px":[u,v],"center_mm":[X,Y,Z],"axis":[ax,ay,az],
//    "box":[x,y,w,h],"confidence":c,"sigma_px":s,"method":"...",
//    "timing_ms":{"detect":..,"match":..,"total":..},"message":"..."}
//
// Required keys: frame (integer >= 0) and status ("ok" or "lost"). An "ok" frame carries
// center_px; a "lost" frame carries none of center_px, center_mm, axis (never a made-up
// value) and its message says why. Optional: latency_ms (>= 0, `drogue track`: from the
// frame's arrival, its two images read and decoded, to its result), timestamp_ns (integer >= 0, of a recording
// that has timestamps: dataset/recording.h), center_mm, axis, box, confidence (in [0,1]),
// sigma_px, method, timing_ms (object of non-negative numbers, kept in the order written),
// message. So the minimal line, which any other tool can write, is
//   {"frame":0,"status":"ok","center_px":[u,v]}
// The pipeline writes every key it has (method always; confidence, 0 when lost, and timing_ms
// on every frame it ran).
// Every number is finite (the writer never writes NaN; the reader rejects NaN/Infinity text).
//
// Conventions are those of camera/stereo_rig.h: center_px and box in raw (distorted) left
// image pixels, integer coordinates at pixel centers; center_mm in the left camera frame, mm;
// axis a unit vector in the left camera frame. sigma_px is the predicted 1-sigma error of
// center_px along each image axis (the standard deviation of the u error and of the v error,
// taken as equal); eval/metrics.h compares it with the measured error.
//
// Numbers are printed by nlohmann-json's shortest round-trip double format, so a value reads
// back bit-exact (far finer than the 1e-6 px the format promises).
#pragma once

#include <cstdio>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "drogue/util/file.h"

namespace drogue {

struct FrameResult {
  int frame = 0;
  std::optional<long long> timestamp_ns;  // of the frame's images, ns, when the input has one
  bool ok = false;                       // status "ok" (true) or "lost" (false)
  std::optional<cv::Point2d> center_px;  // raw left image, px
  std::optional<cv::Point3d> center_in_left_mm;
  std::optional<cv::Vec3d> axis_in_left;  // unit
  std::optional<cv::Rect2d> box_px;       // raw left image, px
  std::optional<double> confidence;       // [0,1]
  std::optional<double> sigma_px;         // predicted 1-sigma error per image axis, px
  std::optional<double> latency_ms;       // from the frame's arrival to its result
  std::string method;                     // "" when a line has none (ReadResults fills it)
  std::vector<std::pair<std::string, double>> timing_ms;  // stage, ms; in order, "total" last
  std::string message;
};

// One JSON line, without the newline. Throws InputError if any number is non-finite, if an
// ok frame has no center_px or a lost frame has a center_px/center_mm/axis, if the axis is
// not unit (|norm - 1| > 1e-6), the confidence is outside [0,1], the frame, sigma_px, a box
// size or a timing is negative.
std::string ToJsonLine(const FrameResult& result);

// Parses one line written by ToJsonLine or by any tool following the rules above. Throws
// InputError describing what is malformed (not JSON, a number too large for a double, a
// missing or mistyped key, a number above 1e9 in magnitude, a violated rule of ToJsonLine).
// Unknown keys are ignored; absent optional keys stay empty.
FrameResult ParseJsonLine(const std::string& line);

// Writes results one line at a time, flushing every line, to a temporary file beside the path
// (util/file.h) that Commit() renames onto it: a run that fails leaves no results file, one
// that dies leaves what it wrote under the temporary name.
class ResultsWriter {
 public:
  // "-" writes to stdout. Throws InputError naming the path if it cannot be opened.
  explicit ResultsWriter(const std::string& path_or_dash);
  ~ResultsWriter();
  ResultsWriter(const ResultsWriter&) = delete;
  ResultsWriter& operator=(const ResultsWriter&) = delete;

  // Throws InputError (see ToJsonLine) for a bad result, or naming the path if writing fails.
  void Write(const FrameResult& result);
  // Closes the file and renames it onto the path (nothing for stdout). Throws InputError
  // naming the path if that fails.
  void Commit();

 private:
  std::string path_;
  std::optional<AtomicOutput> output_;  // none for stdout
  std::FILE* file_;
};

struct MalformedLine {
  int line = 0;         // 1-based line number in the file
  std::string message;  // what is wrong with it
};

struct ReadReport {
  int lines = 0;                         // non-blank lines read
  std::vector<MalformedLine> malformed;  // lines that did not parse, in file order
};

// Reads a results file; blank lines are skipped. A line without "method" gets the file's
// name without its directory and last extension (runs/mine.jsonl: "mine"). Malformed lines are recorded in `report`
// (with their line numbers) and left out of the returned results; if `report` is null the
// first malformed line throws InputError naming the file and line instead. Throws InputError
// naming the path if the file cannot be opened.
std::vector<FrameResult> ReadResults(const std::string& path, ReadReport* report);

}  // namespace drogue
