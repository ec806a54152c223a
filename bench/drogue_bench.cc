// Speed of the pipeline's stages and of one frame end to end, against OpenCV's StereoSGBM on
// the same rectified ROI pair and on the full rectified frame. Single-threaded (main calls
// cv::setNumThreads(1)), on a 1936x1456 stereo pair of the simulator held in memory
// (rendered once; PNG decoding is measured on its own). See bench/README.md.
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "drogue/camera/rectification.h"
#include "drogue/center/methods.h"
#include "drogue/center/paper_eq2.h"
#include "drogue/detect/detector.h"
#include "drogue/eval/groundtruth_box.h"
#include "drogue/pipeline/locator.h"
#include "drogue/pipeline/stage_one.h"
#include "drogue/sim/scenario_library.h"
#include "drogue/track/resize.h"
#include "drogue/track/tracker.h"
#include "drogue/util/image.h"

namespace drogue {
namespace {

// Everything the stages need, computed once: frame 1 of the `smoke` scenario (the drogue at
// 1950 mm, 120 mm left of and 90 mm below the rig axis) and the paper method's
// intermediate results (matches, depth map: every center method can run on them).
struct Fixture {
  Scenario scenario = MakeNamedScenario("smoke");
  StereoFrame frame = RenderScenarioFrame(scenario, 1);
  const StereoRig& rig = scenario.rig;
  Rectification rect = ComputeRectification(rig);
  LocateOptions options = [] {
    LocateOptions o;
    o.method = "paper";
    return o;
  }();
  Locator locator{options, rig};
  cv::Rect2d box_px = GroundTruthBox(rig, *frame.ground_truth);
  LocateResult located = locator.Locate(frame.left, frame.right, box_px);
  std::vector<uchar> left_png, right_png;
  // The ROI pair on one column frame (that of the right ROI), as the stereo filter sees it.
  cv::Mat left_canvas, right_canvas;
  cv::Mat left_full_rect, right_full_rect;  // whole rectified frames
  int min_disparity_px = 0, num_disparities = 0;

  Fixture() {
    cv::imencode(".png", frame.left, left_png);
    cv::imencode(".png", frame.right, right_png);
    const cv::Rect& l = located.roi.left_roi_rect_px;
    const cv::Rect& r = located.roi.right_roi_rect_px;
    const int offset = l.x - r.x;
    left_canvas = cv::Mat(l.height, std::max(offset + l.width, r.width), CV_8UC1, cv::Scalar(0));
    located.roi.left.copyTo(left_canvas(cv::Rect(offset, 0, l.width, l.height)));
    right_canvas = cv::Mat(l.height, left_canvas.cols, CV_8UC1, cv::Scalar(0));
    located.roi.right.copyTo(right_canvas(cv::Rect(0, 0, r.width, r.height)));
    const cv::Rect full(0, 0, rig.image_size.width, rig.image_size.height);
    left_full_rect = RemapRectifiedRoi(frame.left, rig, rect, Camera::kLeft, full);
    right_full_rect = RemapRectifiedRoi(frame.right, rig, rect, Camera::kRight, full);
    // Disparities of 2.6 m .. 1.7 m, the range a multiple of 16.
    min_disparity_px = static_cast<int>(rect.DisparityAtDepth(2600));
    const int max_disparity_px = static_cast<int>(std::ceil(rect.DisparityAtDepth(1700)));
    num_disparities = (max_disparity_px - min_disparity_px + 15) / 16 * 16;
  }
  // The segmentation mask as the locator uses it (none when the segmentation failed).
  cv::Mat Mask() const {
    return located.segmentation.success ? located.segmentation.mask : cv::Mat();
  }
  CenterInput Input() const {
    return {rig, rect, frame.left, frame.right, located.roi_box_raw_px, located.roi, located.depth};
  }
};

const Fixture& Get() {
  static const Fixture fixture;
  return fixture;
}

void BM_DecodePngPair(benchmark::State& state) {
  const Fixture& f = Get();
  for (auto _ : state) {
    benchmark::DoNotOptimize(cv::imdecode(f.left_png, cv::IMREAD_GRAYSCALE));
    benchmark::DoNotOptimize(cv::imdecode(f.right_png, cv::IMREAD_GRAYSCALE));
  }
}
BENCHMARK(BM_DecodePngPair)->Unit(benchmark::kMillisecond);

void BM_Resize(benchmark::State& state) {
  const Fixture& f = Get();
  const int scale = ResizeScale(f.box_px.width);
  for (auto _ : state) benchmark::DoNotOptimize(ReduceImage(f.frame.left, scale));
  state.SetLabel("resize_scale " + std::to_string(scale));
}
BENCHMARK(BM_Resize)->Unit(benchmark::kMillisecond);

void BM_Detect(benchmark::State& state) {
  const Fixture& f = Get();
  std::unique_ptr<Detector> detector;
  try {
    detector = CreateDetector(DetectorOptions());
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  int windows = 0;
  for (auto _ : state) {
    const DetectionResult result = detector->Detect(f.frame.left);
    windows = result.windows_scanned;
    benchmark::DoNotOptimize(result);
  }
  state.SetLabel(std::to_string(windows) + " windows");
}
BENCHMARK(BM_Detect)->Unit(benchmark::kMillisecond);

void BM_Track(benchmark::State& state) {
  const Fixture& f = Get();
  DrogueTracker tracker{TrackerOptions()};
  tracker.Init(f.frame.left, f.box_px);
  for (auto _ : state) {
    const TrackResult tracked = tracker.Update(f.frame.left);
    if (!tracked.success) tracker.Init(f.frame.left, f.box_px);
  }
}
BENCHMARK(BM_Track)->Unit(benchmark::kMillisecond);

void BM_Roi(benchmark::State& state) {
  const Fixture& f = Get();
  for (auto _ : state) {
    benchmark::DoNotOptimize(MakeRoiPair(f.options.roi, f.rig, f.rect, f.frame.left, f.frame.right,
                                         f.located.roi_box_raw_px));
  }
}
BENCHMARK(BM_Roi)->Unit(benchmark::kMillisecond);

// The same through the whole images' rectification maps, computed once (as the Locator does).
void BM_RoiWithMaps(benchmark::State& state) {
  const Fixture& f = Get();
  const RectificationMaps maps = ComputeRectificationMaps(f.rig, f.rect);
  for (auto _ : state) {
    benchmark::DoNotOptimize(MakeRoiPair(f.options.roi, f.rig, f.rect, f.frame.left, f.frame.right,
                                         f.located.roi_box_raw_px, &maps));
  }
}
BENCHMARK(BM_RoiWithMaps)->Unit(benchmark::kMillisecond);

void BM_Segment(benchmark::State& state) {
  const Fixture& f = Get();
  // A copy: SegmentRingCone blurs its input in place (cv::Mat smooth = roi_gray shares the
  // buffer GaussianBlur writes to), which would wear down the fixture's ROI for the others.
  const cv::Mat roi = f.located.roi.left.clone();
  for (auto _ : state) benchmark::DoNotOptimize(SegmentRingCone(f.options.segmentation, roi));
}
BENCHMARK(BM_Segment)->Unit(benchmark::kMillisecond);

// ORB keypoints, descriptors and mutual matching (no GMS).
void BM_Orb(benchmark::State& state) {
  const Fixture& f = Get();
  FeatureMatchOptions options = f.options.match;
  options.use_gms = false;
  for (auto _ : state) {
    benchmark::DoNotOptimize(MatchFeatures(options, f.located.roi.left, f.located.roi.right,
                                           f.Mask()));
  }
}
BENCHMARK(BM_Orb)->Unit(benchmark::kMillisecond);

void BM_Gms(benchmark::State& state) {
  const Fixture& f = Get();
  FeatureMatchOptions options = f.options.match;
  options.use_gms = false;
  const FeatureMatchResult putative = MatchFeatures(options, f.located.roi.left,
                                                    f.located.roi.right, f.Mask());
  for (auto _ : state) {
    benchmark::DoNotOptimize(FilterMatchesGms(f.options.match.gms, f.located.roi.left.size(),
                                              f.located.roi.right.size(), putative.matches));
  }
  state.SetLabel(std::to_string(putative.matches.size()) + " putative matches of " +
                 std::to_string(putative.num_keypoints1) + "/" +
                 std::to_string(putative.num_keypoints2) + " keypoints");
}
BENCHMARK(BM_Gms)->Unit(benchmark::kMillisecond);

void BM_StereoFilter(benchmark::State& state) {
  const Fixture& f = Get();
  const int offset = f.located.roi.left_roi_rect_px.x - f.located.roi.right_roi_rect_px.x;
  std::vector<PointMatch> framed;
  for (const PointMatch& m : f.located.matches.matches) {
    framed.push_back({m.point1_px + cv::Point2d(offset, 0), m.point2_px});
  }
  RectifiedFilterOptions options = f.options.stereo;
  options.min_disparity_px = f.located.roi.min_disparity_px;
  options.max_disparity_px = f.located.roi.max_disparity_px;
  for (auto _ : state) {
    benchmark::DoNotOptimize(FilterRectifiedMatches(options, f.left_canvas, f.right_canvas, framed));
  }
  state.SetLabel(std::to_string(framed.size()) + " matches");
}
BENCHMARK(BM_StereoFilter)->Unit(benchmark::kMillisecond);

// Triangulation of the filtered matches, depth gate and rasterized depth map.
void BM_DepthMap(benchmark::State& state) {
  const Fixture& f = Get();
  const cv::Point2d origin(f.located.roi.right_roi_rect_px.x, f.located.roi.left_roi_rect_px.y);
  std::vector<RectifiedMatch> rectified;
  for (const PointMatch& m : f.located.stereo.matches) {
    rectified.push_back({m.point1_px + origin, m.point2_px + origin});
  }
  for (auto _ : state) {
    benchmark::DoNotOptimize(BuildDepthMap(f.options.depth, f.rect, f.located.roi.left_roi_rect_px,
                                           f.Mask(), rectified));
  }
  state.SetLabel(std::to_string(rectified.size()) + " points");
}
BENCHMARK(BM_DepthMap)->Unit(benchmark::kMillisecond);

void BM_FitDoubleGaussian(benchmark::State& state) {
  const Fixture& f = Get();
  const std::vector<cv::Point2d>& profile =
      std::get<PaperDiagnostics>(f.located.center.diagnostics).horizontal.profile_cells;
  for (auto _ : state) {
    benchmark::DoNotOptimize(FitDoubleGaussian(DoubleGaussianFitOptions(), profile));
  }
  state.SetLabel(std::to_string(profile.size()) + " cells");
}
BENCHMARK(BM_FitDoubleGaussian)->Unit(benchmark::kMicrosecond);

void BM_PaperEq2(benchmark::State& state) {
  const Fixture& f = Get();
  const MidlineFit& midline = std::get<PaperDiagnostics>(f.located.center.diagnostics).horizontal;
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        PaperEq2(midline.edges_cells, f.located.roi_box_raw_px.x, midline.grid_factor));
  }
}
BENCHMARK(BM_PaperEq2);

// Stage 2/3 alone: each center method's Estimate on the frame's depth map.
void BM_Center(benchmark::State& state, const std::string& method) {
  const Fixture& f = Get();
  const std::unique_ptr<CenterEstimator> estimator =
      CreateCenterEstimator(method, f.options.center);
  const CenterInput input = f.Input();
  for (auto _ : state) benchmark::DoNotOptimize(estimator->Estimate(input));
}

// The stage times of the last iteration, ms (where a frame's time goes).
std::string StageLabel(const LocateResult& located) {
  std::string label;
  char text[64];
  for (const auto& [stage, ms] : located.timing_ms) {
    std::snprintf(text, sizeof text, "%s%s %.2f", label.empty() ? "" : ", ", stage.c_str(), ms);
    label += text;
  }
  return label;
}

// One frame through stages 2-3 (Locator::Locate) with the given method.
void BM_Locate(benchmark::State& state, const std::string& method) {
  const Fixture& f = Get();
  LocateOptions options;
  options.method = method;
  const Locator locator(options, f.rig);
  bool success = true;
  LocateResult located;
  for (auto _ : state) {
    located = locator.Locate(f.frame.left, f.frame.right, f.box_px);
    success &= located.success;
  }
  if (!success) state.SkipWithError("the frame was lost");
  state.SetLabel(StageLabel(located));
}

// The KCF way of a tracking frame (the definition of BM_TrackingFrame before tracking by
// measurement): the KCF update on the reduced image, then Locate with the given method on its
// box, with the last iteration's depth as the hint, on the fixture's frame over and over.
void BM_KcfTrackingFrame(benchmark::State& state, const std::string& method) {
  const Fixture& f = Get();
  LocateOptions options;
  options.method = method;
  const Locator locator(options, f.rig);
  DrogueTracker tracker{TrackerOptions()};
  tracker.Init(f.frame.left, f.box_px);
  bool success = true;
  std::optional<double> depth_hint_mm;
  for (auto _ : state) {
    const TrackResult tracked = tracker.Update(f.frame.left);
    if (!tracked.success) {
      tracker.Init(f.frame.left, f.box_px);
      success = false;
      continue;
    }
    const LocateResult located =
        locator.Locate(f.frame.left, f.frame.right, tracker.box_full_px(), {depth_hint_mm});
    success &= located.success;
    depth_hint_mm.reset();
    if (located.center.center_in_left_mm) depth_hint_mm = located.center.center_in_left_mm->z;
  }
  if (!success) state.SkipWithError("tracking or locating failed");
}

// The `sequence` scenario (30 frames, the drogue approaching from 3 m to 1.8 m while it
// sways), rendered once (at the first BM_TrackingFrame, outside its timing) and held in memory.
const std::vector<Dataset::Frame>& Sequence() {
  static const std::vector<Dataset::Frame> frames = [] {
    const Scenario scenario = MakeNamedScenario("sequence");
    std::vector<Dataset::Frame> out;
    for (int i = 0; i < static_cast<int>(scenario.frames.size()); ++i) {
      const StereoFrame rendered = RenderScenarioFrame(scenario, i);
      out.push_back({i, rendered.left, rendered.right, "", {}, {}});
    }
    return out;
  }();
  return frames;
}

// Tracking mode, end to end, as the sequence runner does it: one iteration is
// StageOne::Locate (prediction, KCF when it is not confirmed, detection when that fails
// too) on the next frame of the `sequence` scenario, frames 1..29 in turn. Before frame 1
// (outside the timing) a new StageOne detects the drogue in frame 0. Counters: the share
// of frames whose prediction was confirmed (no KCF), and of lost frames.
void BM_TrackingFrame(benchmark::State& state, const std::string& method) {
  const std::vector<Dataset::Frame>& frames = Sequence();
  LocateOptions options;
  options.method = method;
  const Locator locator(options, MakeNamedScenario("sequence").rig);
  std::unique_ptr<StageOne> stage_one;
  std::size_t next = frames.size();
  double predicted = 0, lost = 0, total = 0;
  for (auto _ : state) {
    if (next == frames.size()) {
      state.PauseTiming();
      stage_one = std::make_unique<StageOne>(StageOneOptions{});
      stage_one->Locate(locator, frames[0]);
      next = 1;
      state.ResumeTiming();
    }
    const LocatedFrame located = stage_one->Locate(locator, frames[next++]);
    bool fallback = located.detector_ran;
    for (const auto& entry : located.stage_one_ms) fallback |= entry.first == "retry";
    predicted += !fallback;
    lost += !(located.located && located.located->success);
    ++total;
  }
  state.counters["predicted"] = predicted / total;
  state.counters["lost"] = lost / total;
}

cv::Ptr<cv::StereoSGBM> MakeSgbm(const Fixture& f) {
  constexpr int kBlock = 5;
  return cv::StereoSGBM::create(f.min_disparity_px, f.num_disparities, kBlock,
                                8 * kBlock * kBlock, 32 * kBlock * kBlock);
}

// OpenCV's semi-global matching on the same rectified ROI pair (one column frame).
void BM_SgbmRoi(benchmark::State& state) {
  const Fixture& f = Get();
  const cv::Ptr<cv::StereoSGBM> sgbm = MakeSgbm(f);
  cv::Mat disparity;
  for (auto _ : state) sgbm->compute(f.left_canvas, f.right_canvas, disparity);
  state.SetLabel(std::to_string(f.left_canvas.cols) + "x" + std::to_string(f.left_canvas.rows) +
                 ", disparities " + std::to_string(f.min_disparity_px) + "+" +
                 std::to_string(f.num_disparities));
}
BENCHMARK(BM_SgbmRoi)->Unit(benchmark::kMillisecond);

void BM_SgbmFullFrame(benchmark::State& state) {
  const Fixture& f = Get();
  const cv::Ptr<cv::StereoSGBM> sgbm = MakeSgbm(f);
  cv::Mat disparity;
  for (auto _ : state) sgbm->compute(f.left_full_rect, f.right_full_rect, disparity);
}
BENCHMARK(BM_SgbmFullFrame)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace drogue

int main(int argc, char** argv) {
  cv::setNumThreads(1);
  for (const std::string& method : drogue::CenterMethodNames()) {
    benchmark::RegisterBenchmark(("BM_Center/" + method).c_str(), drogue::BM_Center, method)
        ->Unit(benchmark::kMillisecond);
  }
  for (const std::string method : {"box", "paper", "stereo-model"}) {
    benchmark::RegisterBenchmark(("BM_Locate/" + method).c_str(), drogue::BM_Locate, method)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("BM_TrackingFrame/" + method).c_str(), drogue::BM_TrackingFrame,
                                 method)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("BM_KcfTrackingFrame/" + method).c_str(),
                                 drogue::BM_KcfTrackingFrame, method)
        ->Unit(benchmark::kMillisecond);
  }
  benchmark::Initialize(&argc, argv);
  drogue::Get();  // render the frame before any timing (and outside a profiler's window)
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
