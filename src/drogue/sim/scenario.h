// Scenarios: lists of stereo frames to render (drogue pose, sensor, lighting, background).
//
// Positions of the named scenarios are given as offsets from the rig axis: the line through
// the midpoint of the two camera centers, parallel to the left optical axis; "distance" is
// the rim center's z in the left frame, mm. The paper's robot arm (section 3.1) moves the
// drogue by +-200 mm in X, +-400 mm in Y and +-100 mm in Z about a nominal 2000 mm, facing
// the cameras, without rotation. Every pose but those of enter-leave keeps the whole drogue
// inside both images: a named scenario pulls an offset towards the rig axis until it fits,
// a scenario file skips the frame (and counts it in skipped_frames). A frame has ground
// truth only while the coupling center projects inside the left image (renderer.h). Motion
// figures are for the paper's rig (PaperRig), of the coupling center in the left image.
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
// - paper-like: the paper scenario's frames with the paper-like drogue: the funnel wall
//   carries an additive texture of +-kPaperLikeWallTextureAlbedo (drogue_model.h,
//   wall_texture_albedo), matchable in its dark bands too, as the paper's "black and white
//   phase" cone that gives its matcher ~1000 matches (section 3.2).
// - offsets: X = 0, +-200, +-400 (Y = 0) and Y = +-200, +-400 (X = 0) at 2000 mm: 9 frames,
//   for the investigation of paper eq. 2 against the offset.
// - hard: 40 random frames: yaw/pitch up to +-15 deg, any roll, distance 1500..4000 mm,
//   stronger blur and noise, gain differences, varying light and backgrounds.
// - sequence: 30 frames of smooth motion (approach from 3000 to 1800 mm with a lateral
//   sinusoid and a slow small attitude change), for tracking.
// - negatives: 20 frames without the drogue (backgrounds only), for detector training.
// - enter-leave: 74 frames at 2500 mm, facing the rig: the drogue starts wholly left of the
//   left image (2 frames), enters at its left edge, crosses it, leaves at its right edge, is
//   wholly outside the left image for 5 frames (turning back unseen; the right camera,
//   whose image of it lies ~260 px further left, still sees part of it), re-enters at the
//   right edge and is wholly inside for the last 3 frames. The rim center moves 2% of the image width a
//   frame horizontally with a +-4% of the height vertical swing: 37.0-37.7 px/frame. 13
//   frames have no ground truth (2 + 5 out of view, 6 partly visible with the center out).
//   It has 74 frames, not ~40, because a crossing at <= 40 px/frame takes ~55 alone.
// - fast: 40 frames near 2000 mm (1950..2050) on a 1:2 Lissajous figure eight (X +-230 mm,
//   Y +-80 mm): 28-58 px/frame (median 35), small attitude changes (yaw +-4, pitch +-3,
//   roll 0..20 deg).
// - scale: 40 frames approaching from 4000 to 1500 mm in 30 frames (geometric: the image
//   of the drogue grows 3.4% a frame, 167 -> 446 px wide), then backing out to 2000 mm in
//   10 (2.8% a frame); X +-120 mm, Y 0..80 mm drift, yaw and pitch +-3 deg: 7-26 px/frame.
// - attitude: 40 frames near 2200 mm (2100..2300) with yaw = 15 sin(2 pi i/40) and pitch =
//   15 cos(2 pi (i-4)/26) deg (both reach +-15), roll 1.5 deg/frame, slow X (+-150 mm, half
//   a period) and Y (+-80 mm) drift: 4-25 px/frame.
// - occlusion: 30 frames of docking: the drogue slowly moving (X +-20 mm, Y 0..15 mm,
//   1950 -> 1850 mm, attitude under 3 deg: 3-8 px/frame) and the probe (probe.h: 25 mm
//   radius, albedo 0.35) from a base at (350, 450, 300) mm in the left frame (lower right
//   of the cameras, out of view in both) pointing at the coupling center, its tip 1000 mm
//   short of it in frame 0, closing by ~13% a frame to 3 mm in the last. The probe enters
//   the image at the bottom edge and crosses the drogue from its lower right; seen from the
//   left camera it is clear of the drogue in frames 0-9, over the funnel from frame 10,
//   over part of the coupling's hole from 17 and over >= 90% of it from 24: heavy
//   occlusion, where an honest estimator says "lost". The ground truth is unchanged.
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
//   probe: { base_mm: [350, 450, 300], tip_mm: [117, 0, 1900],  # the refueling probe in
//            radius_mm: 25, albedo: 0.35 }  # every frame (probe.h); present = enabled,
//                                           # base_mm and tip_mm required (left frame, mm)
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
#include "drogue/sim/probe.h"
#include "drogue/sim/renderer.h"
#include "drogue/sim/sensor.h"

namespace drogue {

inline constexpr double kPaperLikeWallTextureAlbedo = 0.12;  // albedo units

struct ScenarioFrame {
  DroguePose pose;
  bool drogue_visible = true;        // false: background only (no ground truth)
  SensorOptions sensor;
  Lighting lighting;
  BackgroundOptions background;
  ProbeOptions probe;                // the refueling probe (disabled: none)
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
