// Scenarios: lists of stereo frames to render (drogue pose, sensor, lighting, background).
//
// Positions of the named scenarios are given as offsets from the rig axis: the line through
// the midpoint of the two camera centers, parallel to the left optical axis; "distance" is
// the rim center's z in the left frame, mm. The paper's robot arm (section 3.1) moves the
// drogue by +-200 mm in X, +-400 mm in Y and +-100 mm in Z about a nominal 2000 mm, facing
// the cameras, without rotation. Every pose keeps the whole drogue inside both images: a
// named scenario pulls an offset towards the rig axis until it fits, a scenario file skips
// the frame (and counts it in skipped_frames).
//
// Named scenarios (MakeNamedScenario; `seed` keys the noise and any random choice):
// - smoke: 2 frames at moderate offsets near 2000 mm (a quick end-to-end check).
// - paper-horizontal: X sweeps -200..200 mm, 11 steps, at (Y, distance) = (0, 2000),
//   (-200, 1900), (200, 2100): 33 frames.
// - paper-vertical: Y sweeps -400..400 mm, 11 steps, at (X, distance) = (0, 2000),
//   (-100, 1900), (100, 2100): 33 frames.
// - paper: the 10 groups of section 3.3: 5 horizontal X sweeps (-200..200 mm) and 5 vertical
//   Y sweeps (-400..400 mm), 10 frames each, each group at its own distance in 1850..2150 mm
//   and its own cross offset: 100 frames.
// - offsets: X = 0, +-200, +-400 (Y = 0) and Y = +-200, +-400 (X = 0) at 2000 mm: 9 frames,
//   for the investigation of paper eq. 2 against the offset.
// - hard: 40 random frames: yaw/pitch up to +-15 deg, any roll, distance 1500..4000 mm,
//   stronger blur and noise, gain differences, varying light and backgrounds.
// - sequence: 30 frames of smooth motion (approach from 3000 to 1800 mm with a lateral
//   sinusoid and a slow small attitude change), for tracking.
// - negatives: 20 frames without the drogue (backgrounds only), for detector training.
//
// Scenario file (LoadScenarioFile), OpenCV FileStorage YAML; every key but one of `poses` /
// `sweep` is optional; positions are rim centers in the left frame, mm:
//   name: my-scenario
//   seed: 7
//   calibration: calib.yaml          # canonical calibration, relative to this file
//   model: { rim_diameter_mm: 200, depth_mm: 120, num_bands: 4, texture_seed: 3 }  # any field
//   render: { supersampling: 4, box_margin_px: 4 }
//   sensor: { enabled: 1, blur_sigma_px: 0.5, gain_left: 1, gain_right: 0.97,
//             read_noise_gray: 1.5, shot_noise_gray: 0.04 }
//   lighting: { direction_to_light: [-0.3, -0.5, -1], directional: 0.75, ambient: 0.35 }
//   background: { image: building.jpg, distance_mm: 6000, mm_per_texel: 4,
//                 offset_mm: [0, 0], brightness: 0.8, seed: 1 }
//   poses:                          # a list of frames ...
//     - { position_mm: [0, 0, 2000], yaw_deg: 0, pitch_deg: 0, roll_deg: 0, visible: 1 }
//   sweep:                          # ... or a linear sweep
//     { start_mm: [-200, 0, 2000], end_mm: [200, 0, 2000], steps: 11,
//       yaw_deg: 0, pitch_deg: 0, roll_deg: 0 }
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "drogue/camera/stereo_rig.h"
#include "drogue/sim/drogue_model.h"
#include "drogue/sim/renderer.h"
#include "drogue/sim/sensor.h"

namespace drogue {

struct ScenarioFrame {
  DroguePose pose;
  bool drogue_visible = true;        // false: background only (no ground truth)
  SensorOptions sensor;
  Lighting lighting;
  BackgroundOptions background;
};

struct Scenario {
  std::string name;
  StereoRig rig = PaperRig();
  DrogueModel model;
  RenderOptions render;
  std::uint64_t seed = 1;            // noise seed (frames are keyed by their index)
  std::vector<ScenarioFrame> frames;
  int skipped_frames = 0;            // file poses dropped because the drogue left an image
};

// Builds a named scenario for `rig` (poses are fitted into its images). Throws InputError
// for an unknown name (the message lists NamedScenarioNames()).
Scenario MakeNamedScenario(const std::string& name, std::uint64_t seed = 1,
                           const StereoRig& rig = PaperRig());
std::vector<std::string> NamedScenarioNames();

// Reads a scenario file (format above). Throws InputError naming the file and the key.
Scenario LoadScenarioFile(const std::string& path);

// Renders frame `index` of the scenario (background from the frame's options, sensor
// applied with scenario.seed and frame = index); ground_truth->frame = index.
StereoFrame RenderScenarioFrame(const Scenario& scenario, int index);

}  // namespace drogue
