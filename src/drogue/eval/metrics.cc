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
  std::vector<double> u_px, v_px, radial_px, distance_mm, z_mm, sigma_px, sigma_radial_px;
};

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
}

std::string Fixed(const std::optional<double>& value) {
  if (!value) return "-";
  char text[32];
  std::snprintf(text, sizeof text, "%.4f", *value);
  return text;
}

nlohmann::json OrNull(const std::optional<double>& value) {
  return value ? nlohmann::json(*value) : nlohmann::json(nullptr);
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
  std::vector<std::set<int>> seen;
  std::vector<Errors> errors;
  for (const FrameResult& r : results) {
    const auto [it, added] = index_of_method.emplace(r.method, report.methods.size());
    if (added) {
      report.methods.emplace_back().method = r.method;
      seen.emplace_back();
      errors.emplace_back();
    }
    MethodMetrics& m = report.methods[it->second];
    if (!seen[it->second].insert(r.frame).second) {
      m.duplicate_frames.push_back(r.frame);
      continue;
    }
    const auto truth = truth_by_frame.find(r.frame);
    if (truth == truth_by_frame.end()) {
      m.without_ground_truth_frames.push_back(r.frame);
      continue;
    }
    ++m.frames;
    if (!r.ok) {
      ++m.lost;
      continue;
    }
    ++m.ok;
    const GroundTruthRow& gt = *truth->second;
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
  }
  for (std::size_t i = 0; i < report.methods.size(); ++i) {
    MethodMetrics& m = report.methods[i];
    for (const auto& [frame, row] : truth_by_frame) {
      if (!seen[i].contains(frame)) m.missing_frames.push_back(frame);
    }
    Summarize(errors[i], m);
  }
  return report;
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
  add("", [](const MethodMetrics& m) { return m.method; });
  add("frames", [&](const MethodMetrics& m) { return count(m.frames); });
  add("ok", [&](const MethodMetrics& m) { return count(m.ok); });
  add("lost", [&](const MethodMetrics& m) { return count(m.lost); });
  add("missing", [&](const MethodMetrics& m) { return count(m.missing_frames.size()); });
  add("no ground truth",
      [&](const MethodMetrics& m) { return count(m.without_ground_truth_frames.size()); });
  add("duplicates", [&](const MethodMetrics& m) { return count(m.duplicate_frames.size()); });
  add("rms u (px)", [](const MethodMetrics& m) { return Fixed(m.rms_u_px); });
  add("rms v (px)", [](const MethodMetrics& m) { return Fixed(m.rms_v_px); });
  add("bias u (px)", [](const MethodMetrics& m) { return Fixed(m.mean_u_px); });
  add("bias v (px)", [](const MethodMetrics& m) { return Fixed(m.mean_v_px); });
  add("radial mean (px)", [](const MethodMetrics& m) { return Fixed(m.mean_radial_px); });
  add("radial median (px)", [](const MethodMetrics& m) { return Fixed(m.median_radial_px); });
  add("radial p95 (px)", [](const MethodMetrics& m) { return Fixed(m.p95_radial_px); });
  add("radial max (px)", [](const MethodMetrics& m) { return Fixed(m.max_radial_px); });
  add("frames with mm", [&](const MethodMetrics& m) { return count(m.frames_with_mm); });
  add("rms 3d (mm)", [](const MethodMetrics& m) { return Fixed(m.rms_3d_mm); });
  add("rms z (mm)", [](const MethodMetrics& m) { return Fixed(m.rms_z_mm); });
  add("frames with sigma", [&](const MethodMetrics& m) { return count(m.frames_with_sigma); });
  add("sigma ratio", [](const MethodMetrics& m) { return Fixed(m.sigma_ratio); });

  std::size_t label_width = 0, cell_width = 8;
  for (const auto& [label, cells] : rows) {
    label_width = std::max(label_width, label.size());
    for (const std::string& cell : cells) cell_width = std::max(cell_width, cell.size());
  }
  std::string text = "ground truth: " + count(report.ground_truth_frames) +
                     " frames; results: " + count(report.result_lines) + " lines, " +
                     count(report.malformed.size()) + " malformed\n";
  for (const auto& [label, cells] : rows) {
    std::string line = label + std::string(label_width - label.size(), ' ');
    for (const std::string& cell : cells) {
      line += "  " + std::string(cell_width - cell.size(), ' ') + cell;
    }
    text += line + "\n";
  }
  return text;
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
    });
  }
  return j;
}

}  // namespace drogue
