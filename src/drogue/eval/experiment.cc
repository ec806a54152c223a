#include "drogue/eval/experiment.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <thread>

#include "drogue/center/estimator.h"
#include "drogue/dataset/dataset.h"
#include "drogue/eval/experiment_figures.h"
#include "drogue/eval/groundtruth_box.h"
#include "drogue/pipeline/sequence.h"
#include "drogue/pipeline/stage_one.h"
#include "drogue/sim/scenario_library.h"
#include "drogue/util/error.h"
#include "drogue/util/timer.h"

namespace drogue {
namespace {

// (X, Y) of the rig axis (experiment.h), mm.
cv::Point2d RigAxisMm(const StereoRig& rig) {
  const cv::Vec3d axis = rig.RightCenterInLeftMm() / 2;
  return {axis[0], axis[1]};
}

std::string Cell(const std::optional<double>& value, const char* format = "%.4f") {
  if (!value) return "-";
  char text[32];
  std::snprintf(text, sizeof text, format, *value);
  return text;
}

// Per method: of the frames whose drogue lies wholly inside both images and whose result
// carries a box, how many boxes (the compensated ROI) contain the whole projected outline
// (section 3.2: compensation is there so that the ROI covers the drogue). {covered, frames}.
std::pair<int, int> RoiCoverage(const Scenario& scenario, const std::vector<FrameResult>& results,
                                const std::string& method) {
  int covered = 0, frames = 0;
  std::set<int> seen;
  for (const FrameResult& r : results) {
    if (r.method != method || !r.box_px || !seen.insert(r.frame).second) continue;
    if (r.frame >= static_cast<int>(scenario.frames.size())) continue;
    const ScenarioFrame& f = scenario.frames[r.frame];
    if (!f.drogue_visible) continue;
    const DrogueBoxes boxes = ProjectDrogueBoxes(scenario.rig, scenario.model, f.pose);
    if (!boxes.inside_images) continue;
    ++frames;
    covered += (*r.box_px & boxes.left_px) == boxes.left_px;
  }
  return {covered, frames};
}

// The results against the ground truth: Evaluate's report, the error by displacement and
// the stage-1 figures of each method.
void Measure(const ExperimentOptions& options, const Scenario& scenario, const Dataset& dataset,
             const std::vector<FrameResult>& results, const ReadReport& read_report,
             const std::vector<SequenceSummary>& summaries, ExperimentResult& result) {
  result.report = Evaluate(dataset.ground_truth(), results, read_report);
  result.displacement = ErrorByDisplacement(dataset.ground_truth(), results, options.methods,
                                            RigAxisMm(dataset.rig()));
  result.budget = ComputeStageBudget(scenario, dataset, results, options.methods);
  for (std::size_t m = 0; m < options.methods.size(); ++m) {
    const auto [covered, roi_frames] = RoiCoverage(scenario, results, options.methods[m]);
    result.stage_one.push_back(
        {options.methods[m], summaries[m].detections, covered, roi_frames});
  }
}

}  // namespace

std::vector<int> SampleExperimentFrames(int num_frames, int per_group) {
  std::vector<int> indices;
  for (int start = 0; start < num_frames; start += kExperimentGroupSize) {
    const int size = std::min(kExperimentGroupSize, num_frames - start);
    const int take = std::min(per_group, size);
    for (int i = 0; i < take; ++i) {
      indices.push_back(start + (take == 1 ? (size - 1) / 2 : i * (size - 1) / (take - 1)));
    }
  }
  return indices;
}

void RenderExperimentDataset(const StereoRig& rig, const std::vector<DatasetFrame>& frames,
                             const std::string& dir, const std::string& stage,
                             const ExperimentProgress& progress) {
  DatasetWriter writer(dir, rig);
  const int threads = std::max(1u, std::thread::hardware_concurrency());
  const int total = static_cast<int>(frames.size());
  if (progress) progress(stage, 0, total);
  for (int start = 0; start < total; start += threads) {
    const int count = std::min(threads, total - start);
    std::vector<StereoFrame> rendered(count);
    std::vector<std::thread> workers;
    for (int i = 0; i < count; ++i) {
      workers.emplace_back([&, i] {
        const DatasetFrame& f = frames[start + i];
        rendered[i] = RenderScenarioFrame(*f.scenario, f.index);
      });
    }
    for (std::thread& worker : workers) worker.join();
    for (int i = 0; i < count; ++i) {
      writer.Add(frames[start + i].id, rendered[i].left, rendered[i].right,
                 rendered[i].ground_truth);
    }
    if (progress) progress(stage, start + count, total);
  }
  writer.Finish();
}

std::vector<SequenceSummary> RunExperimentMethods(const ExperimentOptions& options,
                                                  const Dataset& dataset,
                                                  const std::string& results_path,
                                                  const std::string& stage,
                                                  const ExperimentProgress& progress,
                                                  std::vector<MethodTiming>& timing) {
  std::vector<SequenceSummary> summaries;
  ResultsWriter writer(results_path);
  for (const std::string& method : options.methods) {
    SequenceOptions sequence;
    sequence.locate.method = method;
    std::unique_ptr<BoxSource> boxes;
    if (options.box_from_groundtruth) {
      boxes = std::make_unique<GroundTruthBoxSource>(dataset);
    } else {
      boxes = std::make_unique<StageOne>(StageOneOptions{});
    }
    const Timer method_timer;
    if (progress) progress(stage + method, 0, dataset.num_frames());
    DatasetSource source(dataset);
    summaries.push_back(RunSequence(sequence, source, *boxes, writer, [&](const SequenceProgress& p) {
      if (progress) progress(stage + method, p.done, p.total);
    }));
    timing.push_back({method, method_timer.ElapsedMs() / 1000, summaries.back().timing});
  }
  writer.Commit();
  return summaries;
}

void ExperimentOptions::Check() const {
  CheckInput(!suite.empty(), "experiment: suite must name a scenario");
  CheckInput(!methods.empty(), "experiment: methods must not be empty");
  const std::vector<std::string>& known = CenterMethodNames();
  std::string list;
  for (const std::string& name : known) list += (list.empty() ? "" : ", ") + name;
  std::set<std::string> seen;
  for (const std::string& method : methods) {
    CheckInput(std::find(known.begin(), known.end(), method) != known.end(),
               "experiment: methods: unknown method '" + method + "' (known: " + list + ")");
    CheckInput(seen.insert(method).second,
               "experiment: methods: '" + method + "' is given twice");
  }
  CheckInput(frames_per_group >= 1 && frames_per_group <= kExperimentGroupSize,
             "experiment: frames_per_group must be in 1.." + std::to_string(kExperimentGroupSize));
  CheckInput(!out_dir.empty(), "experiment: out_dir must be given");
  CheckInput(factors.empty() || suite == kRobustnessSuite,
             "experiment: factors are for suite " + std::string(kRobustnessSuite));
  std::set<std::string> seen_factors;
  for (const std::string& factor : factors) {
    FindSweepFactor(factor);
    CheckInput(seen_factors.insert(factor).second,
               "experiment: factors: '" + factor + "' is given twice");
  }
}

double LateralDisplacementMm(const GroundTruthRow& row, const cv::Point2d& rig_axis_mm) {
  return std::max(std::abs(row.center_in_left_mm.x - rig_axis_mm.x),
                  std::abs(row.center_in_left_mm.y - rig_axis_mm.y));
}

std::vector<MethodDisplacement> ErrorByDisplacement(const std::vector<GroundTruthRow>& truth,
                                                    const std::vector<FrameResult>& results,
                                                    const std::vector<std::string>& methods,
                                                    const cv::Point2d& rig_axis_mm) {
  std::map<int, const GroundTruthRow*> by_frame;
  double max_mm = 0;
  for (const GroundTruthRow& row : truth) {
    by_frame[row.frame] = &row;
    max_mm = std::max(max_mm, LateralDisplacementMm(row, rig_axis_mm));
  }
  const int num_bins = static_cast<int>(max_mm / kDisplacementBinMm) + 1;
  std::vector<MethodDisplacement> out;
  for (const std::string& method : methods) {
    std::vector<double> sum_sq(num_bins, 0);
    std::vector<int> counts(num_bins, 0);
    std::set<int> seen;
    for (const FrameResult& r : results) {
      if (r.method != method || !seen.insert(r.frame).second || !r.ok) continue;
      const auto it = by_frame.find(r.frame);
      if (it == by_frame.end()) continue;
      const int bin = static_cast<int>(LateralDisplacementMm(*it->second, rig_axis_mm) / kDisplacementBinMm);
      const cv::Point2d error = *r.center_px - it->second->center_px;
      sum_sq[bin] += error.dot(error);
      ++counts[bin];
    }
    MethodDisplacement m{method, {}};
    for (int b = 0; b < num_bins; ++b) {
      DisplacementBin bin{b * kDisplacementBinMm, (b + 1) * kDisplacementBinMm, counts[b], {}};
      if (counts[b] > 0) bin.rms_radial_px = std::sqrt(sum_sq[b] / counts[b]);
      m.bins.push_back(bin);
    }
    out.push_back(m);
  }
  return out;
}

nlohmann::json ToJson(const ExperimentOptions& options, const ExperimentResult& result) {
  nlohmann::json j;
  j["suite"] = options.suite;
  j["seed"] = options.seed;
  j["frames_per_group"] = options.frames_per_group;
  j["frames"] = result.frames;
  j["frame_ids"] = result.frame_ids;
  j["box_from_groundtruth"] = options.box_from_groundtruth;
  j["paper_reference"] = {{"rms_v_px", kPaperRmsVerticalPx}, {"rms_u_px", kPaperRmsHorizontalPx}};
  const nlohmann::json evaluated = ToJson(result.report);
  j["ground_truth_frames"] = evaluated["ground_truth_frames"];
  j["result_lines"] = evaluated["result_lines"];
  j["malformed"] = evaluated["malformed"];
  j["methods"] = nlohmann::json::array();
  for (std::size_t m = 0; m < options.methods.size(); ++m) {
    nlohmann::json entry = {{"method", options.methods[m]}};
    for (const nlohmann::json& e : evaluated["methods"]) {
      if (e["method"] == options.methods[m]) entry = e;
    }
    entry["displacement_bins"] = nlohmann::json::array();
    for (const DisplacementBin& bin : result.displacement[m].bins) {
      entry["displacement_bins"].push_back(
          {{"low_mm", bin.low_mm},
           {"high_mm", bin.high_mm},
           {"frames", bin.frames},
           {"rms_radial_px", bin.rms_radial_px ? nlohmann::json(*bin.rms_radial_px) : nullptr}});
    }
    entry["run_s"] = result.timing[m].run_s;
    entry["detector_runs"] = result.stage_one[m].detector_runs;
    entry["roi_covers_drogue"] = {{"covered", result.stage_one[m].roi_covered},
                                  {"frames", result.stage_one[m].roi_frames}};
    for (const auto& [name, timing] : result.timing[m].stages) {
      entry["timing_ms"][name] = {{"median", timing.median_ms}, {"p95", timing.p95_ms}};
    }
    j["methods"].push_back(entry);
  }
  j["timing_s"] = {{"render", result.render_s}, {"run", result.run_s}, {"total", result.total_s}};
  j["plots"] = result.plots;
  j["notes"] = result.notes;
  return j;
}

ExperimentResult RunExperiment(const ExperimentOptions& options,
                               const ExperimentProgress& progress) {
  options.Check();
  const Timer total;
  ExperimentResult result;
  const std::string& out = options.out_dir;
  const Scenario scenario = MakeNamedScenario(options.suite, options.seed);
  result.frame_ids =
      SampleExperimentFrames(static_cast<int>(scenario.frames.size()), options.frames_per_group);
  CheckInput(!result.frame_ids.empty(), "experiment: scenario " + options.suite + " has no frames");
  std::error_code error;
  std::filesystem::create_directories(out, error);
  CheckInput(!error, out + ": cannot create the directory: " + error.message());
  result.frames = static_cast<int>(result.frame_ids.size());
  const std::string data_dir = out + "/data";
  Timer stage;
  std::vector<DatasetFrame> frames;
  for (int id : result.frame_ids) frames.push_back({&scenario, id, id});
  RenderExperimentDataset(scenario.rig, frames, data_dir, "render", progress);
  result.render_s = stage.ElapsedMs() / 1000;

  stage.Restart();
  const Dataset dataset = Dataset::Open(data_dir);
  const std::string results_path = out + "/results.jsonl";
  const std::vector<SequenceSummary> summaries =
      RunExperimentMethods(options, dataset, results_path, "run ", progress, result.timing);
  result.run_s = stage.ElapsedMs() / 1000;

  ReadReport read_report;
  const std::vector<FrameResult> results = ReadResults(results_path, &read_report);
  Measure(options, scenario, dataset, results, read_report, summaries, result);
  if (options.plots) {
    result.plots = WriteExperimentFigures(options, dataset, results, result.displacement,
                                          RigAxisMm(dataset.rig()), result.notes);
  }
  if (options.box_from_groundtruth) {
    result.notes.push_back("stage 1 (detection + tracking) replaced by the ground-truth box");
  }
  result.total_s = total.ElapsedMs() / 1000;
  WriteExperimentJson(out + "/experiment.json", ToJson(options, result));
  result.success = true;
  return result;
}

void WriteExperimentJson(const std::string& path, const nlohmann::json& j) {
  std::ofstream file(path);
  file << j.dump(2) << "\n";
  CheckInput(static_cast<bool>(file), path + ": cannot write");
}

std::string FormatTable1(const ExperimentResult& result) {
  std::vector<std::vector<std::string>> rows = {
      {"method", "vertical RMS (px)", "horizontal RMS (px)", "radial median (px)", "frames",
       "lost", "wrong box", "axis RMS (deg)"}};
  for (const MethodMetrics& m : result.report.methods) {
    rows.push_back({m.method, Cell(m.rms_v_px), Cell(m.rms_u_px), Cell(m.median_radial_px),
                    std::to_string(m.frames), std::to_string(m.lost),
                    std::to_string(m.wrong_box_frames.size()), Cell(m.rms_axis_deg)});
  }
  rows.push_back({"paper (published)", Cell(kPaperRmsVerticalPx), Cell(kPaperRmsHorizontalPx),
                  "-", "100", "-", "-", "-"});
  return "Table 1: RMS of the center point error (" + std::to_string(result.frames) +
         " frames)\n" + FormatRows(rows);
}

std::string FormatStageOneTable(const ExperimentResult& result) {
  std::vector<std::vector<std::string>> rows = {
      {"method", "ok", "lost", "false ok", "wrong box", "appearances", "acquire delay mean",
       "acquire delay max", "losses", "reacquire delay max", "detector runs", "ROI covers"}};
  const auto whole = [](const std::optional<int>& n) { return n ? std::to_string(*n) : "-"; };
  for (const MethodMetrics& m : result.report.methods) {
    std::string runs = "-", covers = "-";
    for (const MethodStageOne& s : result.stage_one) {
      if (s.method != m.method) continue;
      runs = std::to_string(s.detector_runs);
      covers = std::to_string(s.roi_covered) + "/" + std::to_string(s.roi_frames);
    }
    rows.push_back({m.method, std::to_string(m.ok), std::to_string(m.lost),
                    std::to_string(m.false_ok_frames.size()),
                    std::to_string(m.wrong_box_frames.size()), std::to_string(m.appearances.size()),
                    Cell(m.mean_appearance_delay_frames, "%.1f"),
                    whole(m.max_appearance_delay_frames),
                    std::to_string(m.losses_while_visible.size()), whole(m.max_loss_delay_frames),
                    runs, covers});
  }
  return "Stage 1 (frames; delays in frames, \"-\": no such event)\n" + FormatRows(rows);
}

std::string FormatDisplacementTable(const ExperimentResult& result) {
  if (result.displacement.empty()) return "";
  std::vector<std::vector<std::string>> rows = {{"displacement (mm)"}};
  for (const MethodDisplacement& m : result.displacement) rows[0].push_back(m.method);
  const std::vector<DisplacementBin>& first = result.displacement.front().bins;
  for (std::size_t b = 0; b < first.size(); ++b) {
    std::vector<std::string> row = {std::to_string(static_cast<int>(first[b].low_mm)) + "-" +
                                    std::to_string(static_cast<int>(first[b].high_mm))};
    for (const MethodDisplacement& m : result.displacement) {
      row.push_back(Cell(m.bins[b].rms_radial_px) + " (" + std::to_string(m.bins[b].frames) + ")");
    }
    rows.push_back(row);
  }
  // How many times smaller than the first method's each method's error is, per bin.
  std::string ratios;
  const MethodDisplacement& reference = result.displacement.front();
  for (std::size_t m = 1; m < result.displacement.size(); ++m) {
    std::vector<double> values;
    std::string line = reference.method + " / " + result.displacement[m].method + ":";
    for (std::size_t b = 0; b < first.size(); ++b) {
      const auto& ref = reference.bins[b].rms_radial_px;
      const auto& own = result.displacement[m].bins[b].rms_radial_px;
      if (ref && own && *own > 0) {
        values.push_back(*ref / *own);
        line.append(" ").append(Cell(values.back(), "%.2f"));
      } else {
        line += " -";
      }
    }
    const bool grows = values.size() >= 2 && std::is_sorted(values.begin(), values.end());
    ratios += line + (grows ? "  (grows with displacement)\n" : "  (does not grow steadily)\n");
  }
  return "Radial RMS error (px) by lateral displacement max(|X|,|Y|) from the rig axis "
         "(ok frames in parentheses)\n" +
         FormatRows(rows) + "Improvement over " + reference.method + " per bin (ratio of RMS):\n" +
         ratios;
}

}  // namespace drogue
