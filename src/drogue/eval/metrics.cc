#include "drogue/eval/metrics.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numeric>
#include <set>

#include "drogue/util/error.h"
#include "drogue/util/statistics.h"

namespace drogue {
namespace {

double Mean(const std::vector<double>& values) {
  return std::accumulate(values.begin(), values.end(), 0.0) / values.size();
}

double Rms(const std::vector<double>& values) {
  return std::sqrt(std::inner_product(values.begin(), values.end(), values.begin(), 0.0) /
                   values.size());
}

// The errors of one method's ok frames, gathered before the figures are computed.
struct Errors {
  std::vector<double> u_px, v_px, radial_px, distance_mm, z_mm, sigma_px, sigma_radial_px,
      axis_deg;
};

bool BoxContains(const std::optional<cv::Rect2d>& box_px, const cv::Point2d& point_px) {
  return box_px && point_px.x >= box_px->x && point_px.x <= box_px->x + box_px->width &&
         point_px.y >= box_px->y && point_px.y <= box_px->y + box_px->height;
}

double AngleDeg(const cv::Vec3d& a, const cv::Vec3d& b) {
  return std::atan2(cv::norm(a.cross(b)), a.dot(b)) * 180 / CV_PI;
}

// Frames from `from` to the first true entry of `good` at or after it; absent if none.
std::optional<int> Delay(const std::vector<bool>& good, std::size_t from) {
  const auto hit = std::find(good.begin() + from, good.end(), true);
  if (hit == good.end()) return std::nullopt;
  return static_cast<int>(hit - good.begin() - from);
}

void SummarizeDelays(const std::vector<Reacquisition>& events, std::optional<double>& mean,
                     std::optional<int>& max, int& never) {
  std::vector<double> delays;
  for (const Reacquisition& event : events) {
    if (event.delay_frames) {
      delays.push_back(*event.delay_frames);
      max = std::max(max.value_or(0), *event.delay_frames);
    } else {
      ++never;
    }
  }
  if (!delays.empty()) mean = Mean(delays);
}

// The temporal figures of the header over consecutive matched ok frames.
void MeasureTemporal(const std::map<int, const GroundTruthRow*>& truth_by_frame,
                     const std::map<int, const FrameResult*>& result_by_frame, MethodMetrics& m) {
  constexpr double kMinMotionMm = 1;
  std::vector<double> jitter_mm, lag_frames, axis_jitter_deg;
  for (const auto& [frame, r] : result_by_frame) {
    const auto previous = result_by_frame.find(frame - 1);
    if (previous == result_by_frame.end() || !r->ok || !previous->second->ok) continue;
    const FrameResult& p = *previous->second;
    const auto truth = truth_by_frame.find(frame), truth_before = truth_by_frame.find(frame - 1);
    if (truth == truth_by_frame.end() || truth_before == truth_by_frame.end()) continue;
    const GroundTruthRow &g = *truth->second, &g_before = *truth_before->second;
    if (r->center_in_left_mm && p.center_in_left_mm) {
      const cv::Point3d e = *r->center_in_left_mm - g.center_in_left_mm;
      const cv::Point3d e_before = *p.center_in_left_mm - g_before.center_in_left_mm;
      jitter_mm.push_back(cv::norm(e - e_before));
      const cv::Point3d v = g.center_in_left_mm - g_before.center_in_left_mm;
      if (cv::norm(v) >= kMinMotionMm) lag_frames.push_back(-e.dot(v) / v.dot(v));
    }
    if (r->axis_in_left && p.axis_in_left) {
      const cv::Vec3d turn = (*r->axis_in_left - *p.axis_in_left) -
                             (g.axis_in_left - g_before.axis_in_left);
      axis_jitter_deg.push_back(cv::norm(turn) * 180 / CV_PI);
    }
  }
  if (!jitter_mm.empty()) m.jitter_mm = Rms(jitter_mm);
  if (!lag_frames.empty()) m.lag_frames = Mean(lag_frames);
  if (!axis_jitter_deg.empty()) m.axis_jitter_deg = Rms(axis_jitter_deg);
}

// Appearances and losses while visible over the method's sequence (metrics.h).
void FindReacquisitions(const std::map<int, const GroundTruthRow*>& truth_by_frame,
                        const std::map<int, const FrameResult*>& result_by_frame,
                        MethodMetrics& m) {
  std::set<int> sequence;
  for (const auto& [frame, row] : truth_by_frame) sequence.insert(frame);
  for (const auto& [frame, result] : result_by_frame) sequence.insert(frame);
  std::vector<std::vector<int>> runs;  // the visible runs
  bool in_run = false;
  for (const int frame : sequence) {
    const bool visible = truth_by_frame.contains(frame);
    if (visible && !in_run) runs.emplace_back();
    if (visible) runs.back().push_back(frame);
    in_run = visible;
  }
  for (const std::vector<int>& run : runs) {
    std::vector<bool> ok, found;
    for (const int frame : run) {
      const auto result = result_by_frame.find(frame);
      ok.push_back(result != result_by_frame.end() && result->second->ok);
      found.push_back(ok.back() && BoxContains(result->second->box_px,
                                               truth_by_frame.at(frame)->center_px));
    }
    m.appearances.push_back({run.front(), Delay(found, 0)});
    for (std::size_t i = 1; i < run.size(); ++i) {
      if (ok[i - 1] && !ok[i]) m.losses_while_visible.push_back({run[i], Delay(ok, i)});
    }
  }
  SummarizeDelays(m.appearances, m.mean_appearance_delay_frames, m.max_appearance_delay_frames,
                  m.never_acquired);
  SummarizeDelays(m.losses_while_visible, m.mean_loss_delay_frames, m.max_loss_delay_frames,
                  m.never_reacquired);
}

void Summarize(const Errors& e, MethodMetrics& m) {
  if (!e.u_px.empty()) {
    m.mean_u_px = Mean(e.u_px);
    m.mean_v_px = Mean(e.v_px);
    m.rms_u_px = Rms(e.u_px);
    m.rms_v_px = Rms(e.v_px);
    m.mean_radial_px = Mean(e.radial_px);
    m.median_radial_px = Percentile(e.radial_px, 50);
    m.p95_radial_px = Percentile(e.radial_px, 95);
    m.max_radial_px = *std::max_element(e.radial_px.begin(), e.radial_px.end());
  }
  m.frames_with_mm = static_cast<int>(e.distance_mm.size());
  if (!e.distance_mm.empty()) {
    m.rms_3d_mm = Rms(e.distance_mm);
    m.rms_z_mm = Rms(e.z_mm);
  }
  m.frames_with_sigma = static_cast<int>(e.sigma_px.size());
  if (!e.sigma_px.empty() && Rms(e.sigma_px) > 0) {
    // sigma_radial_px holds r / sqrt(2): its RMS is the per-axis RMS error.
    m.sigma_ratio = Rms(e.sigma_radial_px) / Rms(e.sigma_px);
  }
  m.frames_with_axis = static_cast<int>(e.axis_deg.size());
  if (!e.axis_deg.empty()) {
    m.rms_axis_deg = Rms(e.axis_deg);
    m.median_axis_deg = Percentile(e.axis_deg, 50);
    m.max_axis_deg = *std::max_element(e.axis_deg.begin(), e.axis_deg.end());
  }
}

std::string Fixed(const std::optional<double>& value) {
  if (!value) return "-";
  char text[32];
  std::snprintf(text, sizeof text, "%.4f", *value);
  return text;
}

std::string Whole(const std::optional<int>& value) {
  return value ? std::to_string(*value) : "-";
}

// Labels left-aligned, cells right-aligned in columns of one width (at least 8); a row
// without label and cells is a blank line.
std::string LayOutRows(const std::vector<std::pair<std::string, std::vector<std::string>>>& rows) {
  std::size_t label_width = 0, cell_width = 8;
  for (const auto& [label, cells] : rows) {
    label_width = std::max(label_width, label.size());
    for (const std::string& cell : cells) cell_width = std::max(cell_width, cell.size());
  }
  std::string text;
  for (const auto& [label, cells] : rows) {
    if (label.empty() && cells.empty()) {
      text += "\n";
      continue;
    }
    std::string line = label + std::string(label_width - label.size(), ' ');
    for (const std::string& cell : cells) {
      line += "  " + std::string(cell_width - cell.size(), ' ') + cell;
    }
    text += line + "\n";
  }
  return text;
}

template <typename T>
nlohmann::json OrNull(const std::optional<T>& value) {
  return value ? nlohmann::json(*value) : nlohmann::json(nullptr);
}

nlohmann::json EventsJson(const std::vector<Reacquisition>& events) {
  nlohmann::json j = nlohmann::json::array();
  for (const Reacquisition& event : events) {
    j.push_back({{"frame", event.frame}, {"delay_frames", OrNull(event.delay_frames)}});
  }
  return j;
}

}  // namespace

EvalReport Evaluate(const std::vector<GroundTruthRow>& ground_truth,
                    const std::vector<FrameResult>& results, const ReadReport& read_report) {
  std::map<int, const GroundTruthRow*> truth_by_frame;
  for (const GroundTruthRow& row : ground_truth) {
    CheckInput(truth_by_frame.emplace(row.frame, &row).second,
               "ground truth: frame " + std::to_string(row.frame) + " appears twice");
  }
  EvalReport report;
  report.ground_truth_frames = static_cast<int>(ground_truth.size());
  report.result_lines = read_report.lines;
  report.malformed = read_report.malformed;

  std::map<std::string, std::size_t> index_of_method;
  std::vector<std::map<int, const FrameResult*>> result_by_frame;  // the first result of each
  std::vector<Errors> errors;
  for (const FrameResult& r : results) {
    const auto [it, added] = index_of_method.emplace(r.method, report.methods.size());
    if (added) {
      report.methods.emplace_back().method = r.method;
      result_by_frame.emplace_back();
      errors.emplace_back();
    }
    MethodMetrics& m = report.methods[it->second];
    if (!result_by_frame[it->second].emplace(r.frame, &r).second) {
      m.duplicate_frames.push_back(r.frame);
      continue;
    }
    const auto truth = truth_by_frame.find(r.frame);
    if (truth == truth_by_frame.end()) {
      m.without_ground_truth_frames.push_back(r.frame);
      if (r.ok) m.false_ok_frames.push_back(r.frame);
      continue;
    }
    ++m.frames;
    if (!r.ok) {
      ++m.lost;
      continue;
    }
    ++m.ok;
    const GroundTruthRow& gt = *truth->second;
    if (!BoxContains(r.box_px, gt.center_px)) m.wrong_box_frames.push_back(r.frame);
    Errors& e = errors[it->second];
    const cv::Point2d d = *r.center_px - gt.center_px;
    const double radial = std::hypot(d.x, d.y);
    e.u_px.push_back(d.x);
    e.v_px.push_back(d.y);
    e.radial_px.push_back(radial);
    if (r.center_in_left_mm) {
      const cv::Point3d d_mm = *r.center_in_left_mm - gt.center_in_left_mm;
      e.distance_mm.push_back(cv::norm(d_mm));
      e.z_mm.push_back(d_mm.z);
    }
    if (r.sigma_px) {
      e.sigma_px.push_back(*r.sigma_px);
      e.sigma_radial_px.push_back(radial / std::sqrt(2.0));
    }
    if (r.axis_in_left) {
      e.axis_deg.push_back(AngleDeg(*r.axis_in_left, gt.axis_in_left));
    } else {
      ++m.ok_without_axis;
    }
  }
  for (std::size_t i = 0; i < report.methods.size(); ++i) {
    MethodMetrics& m = report.methods[i];
    for (const auto& [frame, row] : truth_by_frame) {
      if (!result_by_frame[i].contains(frame)) m.missing_frames.push_back(frame);
    }
    Summarize(errors[i], m);
    FindReacquisitions(truth_by_frame, result_by_frame[i], m);
    MeasureTemporal(truth_by_frame, result_by_frame[i], m);
  }
  return report;
}

EvalReport EvaluateFiles(const std::string& dataset_dir, const std::string& results_path) {
  const std::vector<GroundTruthRow> truth = ReadGroundTruth(dataset_dir + "/groundtruth.csv");
  ReadReport read_report;
  const std::vector<FrameResult> results = ReadResults(results_path, &read_report);
  return Evaluate(truth, results, read_report);
}

std::string FormatTable(const EvalReport& report) {
  const auto count = [](auto n) { return std::to_string(n); };
  using Row = std::pair<std::string, std::vector<std::string>>;
  std::vector<Row> rows;
  const auto add = [&](const std::string& label, auto cell) {
    Row row{label, {}};
    for (const MethodMetrics& m : report.methods) row.second.push_back(cell(m));
    rows.push_back(row);
  };
  const auto separate = [&] { rows.emplace_back(); };
  add("", [](const MethodMetrics& m) { return m.method; });
  add("frames", [&](const MethodMetrics& m) { return count(m.frames); });
  add("ok", [&](const MethodMetrics& m) { return count(m.ok); });
  add("lost", [&](const MethodMetrics& m) { return count(m.lost); });
  add("missing", [&](const MethodMetrics& m) { return count(m.missing_frames.size()); });
  add("no ground truth",
      [&](const MethodMetrics& m) { return count(m.without_ground_truth_frames.size()); });
  add("duplicates", [&](const MethodMetrics& m) { return count(m.duplicate_frames.size()); });
  separate();
  add("rms u (px)", [](const MethodMetrics& m) { return Fixed(m.rms_u_px); });
  add("rms v (px)", [](const MethodMetrics& m) { return Fixed(m.rms_v_px); });
  add("bias u (px)", [](const MethodMetrics& m) { return Fixed(m.mean_u_px); });
  add("bias v (px)", [](const MethodMetrics& m) { return Fixed(m.mean_v_px); });
  add("radial mean (px)", [](const MethodMetrics& m) { return Fixed(m.mean_radial_px); });
  add("radial median (px)", [](const MethodMetrics& m) { return Fixed(m.median_radial_px); });
  add("radial p95 (px)", [](const MethodMetrics& m) { return Fixed(m.p95_radial_px); });
  add("radial max (px)", [](const MethodMetrics& m) { return Fixed(m.max_radial_px); });
  separate();
  add("frames with mm", [&](const MethodMetrics& m) { return count(m.frames_with_mm); });
  add("rms 3d (mm)", [](const MethodMetrics& m) { return Fixed(m.rms_3d_mm); });
  add("rms z (mm)", [](const MethodMetrics& m) { return Fixed(m.rms_z_mm); });
  add("frames with sigma", [&](const MethodMetrics& m) { return count(m.frames_with_sigma); });
  add("sigma ratio", [](const MethodMetrics& m) { return Fixed(m.sigma_ratio); });
  separate();
  add("frames with axis", [&](const MethodMetrics& m) { return count(m.frames_with_axis); });
  add("ok without axis", [&](const MethodMetrics& m) { return count(m.ok_without_axis); });
  add("axis rms (deg)", [](const MethodMetrics& m) { return Fixed(m.rms_axis_deg); });
  add("axis median (deg)", [](const MethodMetrics& m) { return Fixed(m.median_axis_deg); });
  add("axis max (deg)", [](const MethodMetrics& m) { return Fixed(m.max_axis_deg); });
  separate();
  add("jitter (mm)", [](const MethodMetrics& m) { return Fixed(m.jitter_mm); });
  add("lag (frames)", [](const MethodMetrics& m) { return Fixed(m.lag_frames); });
  add("axis jitter (deg)", [](const MethodMetrics& m) { return Fixed(m.axis_jitter_deg); });
  separate();
  add("wrong box", [&](const MethodMetrics& m) { return count(m.wrong_box_frames.size()); });
  add("false ok", [&](const MethodMetrics& m) { return count(m.false_ok_frames.size()); });
  add("appearances", [&](const MethodMetrics& m) { return count(m.appearances.size()); });
  add("acquire delay mean (frames)",
      [](const MethodMetrics& m) { return Fixed(m.mean_appearance_delay_frames); });
  add("acquire delay max (frames)",
      [](const MethodMetrics& m) { return Whole(m.max_appearance_delay_frames); });
  add("never acquired", [&](const MethodMetrics& m) { return count(m.never_acquired); });
  add("losses while visible",
      [&](const MethodMetrics& m) { return count(m.losses_while_visible.size()); });
  add("reacquire delay mean (frames)",
      [](const MethodMetrics& m) { return Fixed(m.mean_loss_delay_frames); });
  add("reacquire delay max (frames)",
      [](const MethodMetrics& m) { return Whole(m.max_loss_delay_frames); });
  add("never reacquired", [&](const MethodMetrics& m) { return count(m.never_reacquired); });
  return "ground truth: " + count(report.ground_truth_frames) + " frames; results: " +
         count(report.result_lines) + " lines, " + count(report.malformed.size()) +
         " malformed\n" + LayOutRows(rows);
}

nlohmann::json ToJson(const EvalReport& report) {
  nlohmann::json j;
  j["ground_truth_frames"] = report.ground_truth_frames;
  j["result_lines"] = report.result_lines;
  j["malformed"] = nlohmann::json::array();
  for (const MalformedLine& bad : report.malformed) {
    j["malformed"].push_back({{"line", bad.line}, {"message", bad.message}});
  }
  j["methods"] = nlohmann::json::array();
  for (const MethodMetrics& m : report.methods) {
    j["methods"].push_back({
        {"method", m.method},
        {"frames", m.frames},
        {"ok", m.ok},
        {"lost", m.lost},
        {"missing", m.missing_frames.size()},
        {"missing_frames", m.missing_frames},
        {"without_ground_truth", m.without_ground_truth_frames.size()},
        {"without_ground_truth_frames", m.without_ground_truth_frames},
        {"duplicates", m.duplicate_frames.size()},
        {"duplicate_frames", m.duplicate_frames},
        {"mean_u_px", OrNull(m.mean_u_px)},
        {"mean_v_px", OrNull(m.mean_v_px)},
        {"rms_u_px", OrNull(m.rms_u_px)},
        {"rms_v_px", OrNull(m.rms_v_px)},
        {"mean_radial_px", OrNull(m.mean_radial_px)},
        {"median_radial_px", OrNull(m.median_radial_px)},
        {"p95_radial_px", OrNull(m.p95_radial_px)},
        {"max_radial_px", OrNull(m.max_radial_px)},
        {"frames_with_mm", m.frames_with_mm},
        {"rms_3d_mm", OrNull(m.rms_3d_mm)},
        {"rms_z_mm", OrNull(m.rms_z_mm)},
        {"frames_with_sigma", m.frames_with_sigma},
        {"sigma_ratio", OrNull(m.sigma_ratio)},
        {"frames_with_axis", m.frames_with_axis},
        {"ok_without_axis", m.ok_without_axis},
        {"rms_axis_deg", OrNull(m.rms_axis_deg)},
        {"median_axis_deg", OrNull(m.median_axis_deg)},
        {"max_axis_deg", OrNull(m.max_axis_deg)},
        {"jitter_mm", OrNull(m.jitter_mm)},
        {"lag_frames", OrNull(m.lag_frames)},
        {"axis_jitter_deg", OrNull(m.axis_jitter_deg)},
        {"wrong_box", m.wrong_box_frames.size()},
        {"wrong_box_frames", m.wrong_box_frames},
        {"false_ok", m.false_ok_frames.size()},
        {"false_ok_frames", m.false_ok_frames},
        {"appearances", m.appearances.size()},
        {"appearance_delays", EventsJson(m.appearances)},
        {"mean_appearance_delay_frames", OrNull(m.mean_appearance_delay_frames)},
        {"max_appearance_delay_frames", OrNull(m.max_appearance_delay_frames)},
        {"never_acquired", m.never_acquired},
        {"losses_while_visible", m.losses_while_visible.size()},
        {"loss_delays", EventsJson(m.losses_while_visible)},
        {"mean_loss_delay_frames", OrNull(m.mean_loss_delay_frames)},
        {"max_loss_delay_frames", OrNull(m.max_loss_delay_frames)},
        {"never_reacquired", m.never_reacquired},
    });
  }
  return j;
}

std::string FormatRows(const std::vector<std::vector<std::string>>& rows) {
  std::vector<std::size_t> widths;
  for (const auto& row : rows) {
    widths.resize(std::max(widths.size(), row.size()), 0);
    for (std::size_t c = 0; c < row.size(); ++c) widths[c] = std::max(widths[c], row[c].size());
  }
  std::string text;
  for (const auto& row : rows) {
    for (std::size_t c = 0; c < row.size(); ++c) {
      const std::string pad(widths[c] - row[c].size(), ' ');
      text += c == 0 ? row[c] + pad : "  " + pad + row[c];
    }
    text += "\n";
  }
  return text;
}

}  // namespace drogue
