// The named scenarios (MakeNamedScenario; `seed` keys the noise and any random choice).
//
// Positions are given as offsets from the rig axis: the line through the midpoint of the two
// camera centers, parallel to the left optical axis; "distance" is the rim center's z in the
// left frame, mm. The paper's robot arm (section 3.1) moves the drogue by +-200 mm in X,
// +-400 mm in Y and +-100 mm in Z about a nominal 2000 mm, facing the cameras, without
// rotation. Motion in px/frame is of the coupling center in the left image of the paper's rig
// (PaperRig); scenario_test checks the ranges given here and prints the figures.
//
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
//   wholly outside the left image for a few frames (turning back unseen; the right camera,
//   whose image of it lies further left, still sees part of it), re-enters at the right edge
//   and is wholly inside for the last 3 frames. The rim center moves 2% of the image width a
//   frame horizontally with a +-4% of the height vertical swing: 25-40 px/frame. Frames out
//   of view, and partly visible ones whose coupling center is outside, have no ground truth.
// - fast: 40 frames near 2000 mm (1950..2050) on a 1:2 Lissajous figure eight (X +-230 mm,
//   Y +-80 mm): 25-60 px/frame, small attitude changes (yaw +-4, pitch +-3, roll 0..20 deg).
// - scale: 40 frames approaching from 4000 to 1500 mm in 30 frames, then backing out to
//   2000 mm in 10, each part geometric (the image of the drogue grows or shrinks by the same
//   ratio each frame, at most 3.5%); X +-120 mm, Y 0..80 mm drift, yaw and pitch +-3 deg.
// - attitude: 40 frames near 2200 mm (2100..2300) with yaw = 15 sin(2 pi i/40) and pitch =
//   15 cos(2 pi (i-4)/26) deg (both reach +-15), roll 1.5 deg/frame, slow X (+-150 mm, half
//   a period) and Y (+-80 mm) drift.
// - occlusion: 30 frames of docking: the drogue slowly moving (X +-20 mm, Y 0..15 mm,
//   1950 -> 1850 mm, attitude under 3 deg: under 10 px/frame) and the probe (probe.h: 25 mm
//   radius, albedo 0.35) from a base at (350, 450, 300) mm in the left frame (lower right
//   of the cameras, out of view in both) pointing at the coupling center, its tip 1000 mm
//   short of it in frame 0, closing by ~13% a frame to 3 mm in the last. The probe enters
//   the image at the bottom edge and crosses the drogue from its lower right; seen from the
//   left camera it is clear of the drogue in frame 0 and covers the whole coupling hole in
//   the last: heavy occlusion, where an honest estimator says "lost". The ground truth is
//   unchanged.
// Appearance scenarios (issue 12: renderer.h, sensor.h and drogue_model.h's appearance
// options; the ground truth is exact in all of them, with motion blur the pose at
// mid-exposure). Their poses: random places at 1700..3000 mm, offsets X +-300, Y +-250 mm,
// yaw and pitch +-10 deg, any roll (motion-blur: its own path).
// - glare: 40 frames, the randomized drogue (RandomizeDrogueAppearance: canopy panels
//   between 8-16 ribs, a glossy canopy, a metal coupling with a rounded lip, a 30-60 mm
//   bore) under the sun behind the rig, 5-40 deg off its axis (RandomSun): glints on the
//   coupling and the canopy, the bore partly lit; sky backgrounds (RandomSky).
// - backlit: 40 frames, the randomized drogue with the sun ahead, 3-22 deg off the axis (in
//   view or near it, with a halo), a bright sky: a dark drogue against the glare.
// - motion-blur: 40 frames on a figure eight (X +-230 mm, Y +-80 mm, 1900..2100 mm) at up
//   to ~0.9 m/s with 20-60 deg/s of roll, exposure 4-10 ms (up to ~9 mm of travel).
// - exposure: 40 frames, left gain 0.5..2, the right's 0.5..2 times it, vignetting up to
//   0.4 (the white paint saturates on the bright frames).
// - compressed: 40 frames, JPEG of quality 15..60.
// - realistic: 60 frames, the randomized drogue and each frame a random appearance
//   (RandomizeAppearance): the sun behind (60%) or ahead (40%), a sky (75%, a third of them
//   with the tanker's underside) or a photo, gains, vignetting, motion blur (half the frames),
//   defocus (40%), JPEG (70%).
#pragma once

#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "drogue/camera/stereo_rig.h"
#include "drogue/sim/scenario.h"

namespace drogue {

inline constexpr double kPaperLikeWallTextureAlbedo = 0.12;  // albedo units

// Sweeps (the breakdown curves of eval/robustness.h): one factor at a level, everything else
// fixed. A sweep scenario has kSweepFramesPerLevel frames: random poses as the appearance
// scenarios' (1700..3000 mm, X +-300, Y +-250 mm, yaw and pitch +-10 deg, any roll) and any
// per-frame random choice drawn from `seed` alone, so every level of every factor shows the
// same poses (and the same noise pattern, keyed by the frame index); only the factor differs.
// Factors (SweepFactors(), levels mildest first):
// - motion-blur: the blur's length at the coupling center in the left image, px: a 10 ms
//   exposure (15 sub-frames) with a lateral velocity (in the left x-y plane, a random
//   direction per frame) of level * z / (fx * 10 ms), z the coupling center's depth.
//   0 = no exposure time.
// - defocus: the defocus disc's diameter at the coupling center, px: the lens focused at
//   kSweepFocusDistanceMm with the aperture that gives that disc at the coupling center's
//   depth (sensor.h). 0 = no defocus.
// - noise: the read noise's standard deviation, gray levels (shot noise as the default).
// - glare: the metal coupling's specular reflectance (the canopy's: 0.2 times it) of the
//   glare scenario's randomized drogue (RandomizeDrogueAppearance, its bore removed so the
//   hole stays dark: glints only) under the sun behind the rig (RandomSun) and a sky
//   (RandomSky). 0 = matte, under the same sun and sky.
// - jpeg: the JPEG quality of both images (1..100, lower is worse).
// The other factors render the default drogue in front of the named scenarios' default photo.
inline constexpr int kSweepFramesPerLevel = 10;
inline constexpr double kSweepFocusDistanceMm = 100000;  // defocus: the lens's focus, mm

struct SweepFactor {
  std::string name;             // motion-blur, defocus, noise, glare, jpeg
  std::string level_name;       // what a level is, with its unit
  std::vector<double> levels;   // mildest first
};
const std::vector<SweepFactor>& SweepFactors();
// The factor named `name`; throws InputError for an unknown one (the message lists them).
const SweepFactor& FindSweepFactor(const std::string& name);

// The sweep scenario of factor `name` at `level` (above). Throws InputError for an unknown
// factor (FindSweepFactor) or a level outside the factor's range (negative, or a JPEG
// quality outside 1..100).
Scenario MakeSweepScenario(const std::string& name, double level, std::uint64_t seed = 1,
                           const StereoRig& rig = PaperRig());

// Builds a named scenario for `rig` (poses are fitted into its images). Throws InputError
// for an unknown name (the message lists NamedScenarioNames()).
Scenario MakeNamedScenario(const std::string& name, std::uint64_t seed = 1,
                           const StereoRig& rig = PaperRig());
std::vector<std::string> NamedScenarioNames();

// Appearance randomization (the scenarios above; for training with one seed): the drogue's
// materials, canopy panels and bore (the ranges of glare); a sky of random brightness and
// clouds (and the tanker's underside if `tanker`); the sun behind the rig or `ahead`; and
// everything of one frame (its light, background, sensor and motion).
void RandomizeDrogueAppearance(std::mt19937_64& rng, DrogueModel* model);
BackgroundOptions RandomSky(std::mt19937_64& rng, bool tanker);
Lighting RandomSun(std::mt19937_64& rng, bool ahead);
void RandomizeAppearance(std::mt19937_64& rng, ScenarioFrame* frame);

// The scenario of a render: the scenario file `file` (sim/scenario_file.h) when not empty,
// else the named scenario `name`. `seed` and `rig`, when given, replace the file's own (its
// frames whose drogue is not inside both images of the new rig are dropped and counted in
// skipped_frames) or the named scenario's defaults (1 and PaperRig()).
Scenario SelectScenario(const std::string& name, const std::string& file,
                        const std::optional<std::uint64_t>& seed,
                        const std::optional<StereoRig>& rig);

}  // namespace drogue
