#include "drogue/eval/robustness.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>

#include "drogue/eval/metrics.h"
#include "drogue/eval/plot.h"
#include "drogue/util/error.h"
#include "drogue/util/timer.h"

namespace drogue {
namespace {

std::string Number(double value, const char* format = "%g") {
  char text[32];
  std::snprintf(text, sizeof text, format, value);
  return text;
}

}  // namespace

const std::vector<std::string>& RobustnessDefaultMethods() {
  static const std::vector<std::string> methods = {"box", "ellipse", "paper-midpoint",
                                                   "stereo-model"};
  return methods;
}

std::vector<MethodCurve> BreakdownByLevel(const std::vector<GroundTruthRow>& truth,
                                          const std::vector<FrameResult>& results,
                                          const std::vector<std::string>& methods,
                                          const std::vector<double>& levels) {
  const int num_levels = static_cast<int>(levels.size());
  const auto level_of = [&](int frame) { return frame / kSweepFramesPerLevel; };
  std::map<int, const GroundTruthRow*> by_frame;
  std::vector<int> frames(num_levels, 0);
  for (const GroundTruthRow& row : truth) {
    if (row.frame < 0 || level_of(row.frame) >= num_levels) continue;
    by_frame[row.frame] = &row;
    ++frames[level_of(row.frame)];
  }
  std::vector<MethodCurve> curves;
  for (const std::string& method : methods) {
    std::vector<double> sum_sq(num_levels, 0);
    std::vector<int> ok(num_levels, 0), wrong(num_levels, 0);
    std::set<int> seen;
    for (const FrameResult& r : results) {
      if (r.method != method || !seen.insert(r.frame).second || !r.ok) continue;
      const auto it = by_frame.find(r.frame);
      if (it == by_frame.end()) continue;
      const int level = level_of(r.frame);
      const double error_px = cv::norm(*r.center_px - it->second->center_px);
      sum_sq[level] += error_px * error_px;
      ++ok[level];
      wrong[level] += error_px > kWrongCenterPx;
    }
    MethodCurve curve{method, {}};
    for (int l = 0; l < num_levels; ++l) {
      LevelFigures f;
      f.level = levels[l];
      f.frames = frames[l];
      f.ok = ok[l];
      f.lost = frames[l] - ok[l];
      f.wrong = wrong[l];
      f.lost_percent = frames[l] > 0 ? 100.0 * f.lost / frames[l] : 0;
      if (ok[l] > 0) f.rms_radial_px = std::sqrt(sum_sq[l] / ok[l]);
      curve.levels.push_back(f);
    }
    curves.push_back(curve);
  }
  return curves;
}

RobustnessResult RunRobustness(const ExperimentOptions& options,
                               const ExperimentProgress& progress) {
  options.Check();
  CheckInput(options.suite == kRobustnessSuite,
             "experiment: RunRobustness needs suite " + std::string(kRobustnessSuite));
  const Timer total;
  RobustnessResult result;
  const std::string& out = options.out_dir;
  std::error_code error;
  std::filesystem::create_directories(out, error);
  CheckInput(!error, out + ": cannot create the directory: " + error.message());
  std::vector<std::string> names = options.factors;
  if (names.empty()) {
    for (const SweepFactor& f : SweepFactors()) names.push_back(f.name);
  }
  const std::vector<int> indices =
      SampleExperimentFrames(kSweepFramesPerLevel, options.frames_per_group);
  for (const std::string& name : names) {
    const SweepFactor& factor = FindSweepFactor(name);
    std::vector<Scenario> scenarios;
    for (double level : factor.levels) {
      scenarios.push_back(MakeSweepScenario(name, level, options.seed));
    }
    std::vector<DatasetFrame> frames;
    for (std::size_t l = 0; l < scenarios.size(); ++l) {
      for (int index : indices) {
        frames.push_back({&scenarios[l], index, static_cast<int>(l) * kSweepFramesPerLevel + index});
      }
    }
    const std::string dir = out + "/" + name;
    Timer stage;
    RenderExperimentDataset(scenarios.front().rig, frames, dir + "/data", "render " + name,
                            progress);
    result.render_s += stage.ElapsedMs() / 1000;
    result.frames += static_cast<int>(frames.size());

    stage.Restart();
    const Dataset dataset = Dataset::Open(dir + "/data");
    std::vector<MethodTiming> timing;
    RunExperimentMethods(options, dataset, dir + "/results.jsonl", name + ": run ", progress,
                         timing);
    result.run_s += stage.ElapsedMs() / 1000;
    ReadReport read_report;
    const std::vector<FrameResult> results = ReadResults(dir + "/results.jsonl", &read_report);
    FactorBreakdown breakdown{
        factor, BreakdownByLevel(dataset.ground_truth(), results, options.methods, factor.levels)};
    if (options.plots && PlotBreakdown(out, breakdown)) {
      result.plots.push_back(out + "/breakdown_" + name + ".png");
    }
    result.factors.push_back(breakdown);
  }
  if (options.plots && !GnuplotAvailable()) {
    result.notes.push_back("gnuplot not found: breakdown_*.png not drawn (apt-get install gnuplot-nox)");
  }
  if (options.box_from_groundtruth) {
    result.notes.push_back("stage 1 (detection + tracking) replaced by the ground-truth box");
  }
  result.total_s = total.ElapsedMs() / 1000;
  WriteExperimentJson(out + "/experiment.json", ToJson(options, result));
  result.success = true;
  return result;
}

nlohmann::json ToJson(const ExperimentOptions& options, const RobustnessResult& result) {
  nlohmann::json j;
  j["suite"] = options.suite;
  j["seed"] = options.seed;
  j["frames_per_level"] = options.frames_per_group;
  j["box_from_groundtruth"] = options.box_from_groundtruth;
  j["wrong_center_px"] = kWrongCenterPx;
  j["methods"] = options.methods;
  j["frames"] = result.frames;
  j["factors"] = nlohmann::json::array();
  for (const FactorBreakdown& b : result.factors) {
    nlohmann::json factor = {{"factor", b.factor.name},
                             {"level_name", b.factor.level_name},
                             {"levels", b.factor.levels},
                             {"methods", nlohmann::json::array()}};
    for (const MethodCurve& curve : b.methods) {
      nlohmann::json levels = nlohmann::json::array();
      for (const LevelFigures& f : curve.levels) {
        levels.push_back({{"level", f.level},
                          {"frames", f.frames},
                          {"ok", f.ok},
                          {"lost", f.lost},
                          {"lost_percent", f.lost_percent},
                          {"wrong", f.wrong},
                          {"rms_radial_px",
                           f.rms_radial_px ? nlohmann::json(*f.rms_radial_px) : nullptr}});
      }
      factor["methods"].push_back({{"method", curve.method}, {"levels", levels}});
    }
    j["factors"].push_back(factor);
  }
  j["timing_s"] = {{"render", result.render_s}, {"run", result.run_s}, {"total", result.total_s}};
  j["plots"] = result.plots;
  j["notes"] = result.notes;
  return j;
}

std::string FormatBreakdownTables(const RobustnessResult& result) {
  std::string text;
  for (const FactorBreakdown& b : result.factors) {
    std::vector<std::vector<std::string>> rows = {{b.factor.name}};
    for (const MethodCurve& curve : b.methods) {
      rows[0].insert(rows[0].end(), {curve.method + " RMS", "lost", "wrong"});
    }
    for (std::size_t l = 0; l < b.factor.levels.size(); ++l) {
      std::vector<std::string> row = {Number(b.factor.levels[l])};
      for (const MethodCurve& curve : b.methods) {
        const LevelFigures& f = curve.levels[l];
        row.push_back(f.rms_radial_px ? Number(*f.rms_radial_px, "%.3f") : "-");
        row.push_back(std::to_string(f.lost) + "/" + std::to_string(f.frames));
        row.push_back(std::to_string(f.wrong));
      }
      rows.push_back(row);
    }
    text += b.factor.name + ": " + b.factor.level_name + "; radial RMS (px) of the ok frames, " +
            "lost frames, wrong (ok, > " + Number(kWrongCenterPx) + " px off)\n" +
            FormatRows(rows) + "\n";
  }
  return text;
}

}  // namespace drogue
