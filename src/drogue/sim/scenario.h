// Scenarios: lists of stereo frames to render (drogue pose, sensor, lighting, background),
// built by name (sim/scenario_library.h) or read from a file (sim/scenario_file.h).
//
// Every frame of a scenario but those of the named enter-leave keeps the whole drogue inside
// both images, at least kScenarioInsideMarginPx from every border: a named scenario pulls an
// offset towards the rig axis until it fits, a scenario file skips the frame (and counts it
// in skipped_frames). A frame has ground truth only while the coupling center projects inside
// the left image (renderer.h).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "drogue/camera/stereo_rig.h"
#include "drogue/sim/drogue_model.h"
#include "drogue/sim/probe.h"
#include "drogue/sim/renderer.h"
#include "drogue/sim/sensor.h"

namespace drogue {

// Least distance between the drogue's outline and an image border in a fitted frame, px.
inline constexpr double kScenarioInsideMarginPx = 2;

struct ScenarioFrame {
  DroguePose pose;
  bool drogue_visible = true;        // false: background only (no ground truth)
  SensorOptions sensor;
  Lighting lighting;
  BackgroundOptions background;
  ProbeOptions probe;                // the refueling probe (disabled: none)
  // The drogue's motion at mid-exposure (motion blur, SensorOptions::exposure_ms): the rim
  // center's velocity and the angular velocity about it, both in the left frame.
  cv::Vec3d velocity_mm_per_s = {0, 0, 0};
  cv::Vec3d angular_velocity_deg_per_s = {0, 0, 0};
};

// The frame's pose `t_s` seconds after mid-exposure: the rim center moved by velocity * t,
// the drogue turned by angular_velocity * t (a rotation about the rim center).
DroguePose PoseAtTime(const ScenarioFrame& frame, double t_s);

struct Scenario {
  std::string name;
  StereoRig rig = PaperRig();
  DrogueModel model;
  RenderOptions render;
  std::uint64_t seed = 1;            // noise seed (frames are keyed by their index)
  std::vector<ScenarioFrame> frames;
  int skipped_frames = 0;            // file poses dropped because the drogue left an image
};

// Renders frame `index` of the scenario (background from the frame's options, sensor
// applied with scenario.seed and frame = index); ground_truth->frame = index. With an
// exposure time (SensorOptions::exposure_ms) the drogue is rendered at the poses
// PoseAtTime(frame, t) of the sub-frames, t evenly spread over the exposure around its
// middle; the ground truth is the pose at mid-exposure (t = 0), the frame's pose.
StereoFrame RenderScenarioFrame(const Scenario& scenario, int index);

struct RenderSummary {
  int frames = 0;
  double render_ms = 0;            // spent in RenderScenarioFrame, all frames
  std::vector<std::string> notes;  // the distinct frame messages (backgrounds used), sorted
};

// Renders every frame of the scenario into the dataset directory `out_dir`
// (dataset/dataset.h's DatasetWriter: the directory is replaced whole, only on success).
// `on_frame(done, note)` is called after each frame, `note` being its message when no frame
// before had it ("" otherwise). Throws InputError when the scenario has no frame or
// `out_dir` cannot be written.
RenderSummary RenderDataset(
    const Scenario& scenario, const std::string& out_dir,
    const std::function<void(int done, const std::string& note)>& on_frame = {});

}  // namespace drogue
