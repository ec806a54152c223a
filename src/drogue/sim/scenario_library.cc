#include "drogue/sim/scenario_library.h"

#include <cmath>
#include <functional>
#include <map>
#include <random>

#include "drogue/sim/scenario_file.h"
#include "drogue/util/error.h"

namespace drogue {
namespace {

std::vector<double> Sweep(double from, double to, int steps) {
  std::vector<double> values;
  for (int i = 0; i < steps; ++i) values.push_back(steps == 1 ? from : from + (to - from) * i / (steps - 1));
  return values;
}

// Builds the frames of a named scenario. Offsets (dx, dy) are from the rig axis.
class Builder {
 public:
  Builder(Scenario* scenario, ScenarioFrame defaults) : s_(scenario), defaults_(std::move(defaults)) {}

  // Adds a frame, pulling the offset towards the rig axis until the drogue fits.
  ScenarioFrame& Add(double dx, double dy, double distance_mm, double yaw_deg = 0,
                     double pitch_deg = 0, double roll_deg = 0) {
    for (int percent = 100; percent >= 0; --percent) {
      const double f = percent / 100.0;
      const DroguePose pose = Pose(f * dx, f * dy, distance_mm, yaw_deg, pitch_deg, roll_deg);
      if (ProjectDrogueBoxes(s_->rig, s_->model, pose, kScenarioInsideMarginPx).inside_images) {
        return Push(pose);
      }
    }
    throw InputError("scenario " + s_->name + ": the drogue does not fit into the images at " +
                     std::to_string(distance_mm) + " mm");
  }
  // Adds a frame at the offset as given, even if the drogue leaves the images.
  ScenarioFrame& AddUnfitted(double dx, double dy, double distance_mm, double yaw_deg = 0,
                             double pitch_deg = 0, double roll_deg = 0) {
    return Push(Pose(dx, dy, distance_mm, yaw_deg, pitch_deg, roll_deg));
  }
  DrogueModel& model() { return s_->model; }
  ScenarioFrame& AddNegative() {
    ScenarioFrame frame = defaults_;
    frame.drogue_visible = false;
    s_->frames.push_back(frame);
    return s_->frames.back();
  }
  const Scenario& scenario() const { return *s_; }

 private:
  DroguePose Pose(double dx, double dy, double distance_mm, double yaw_deg, double pitch_deg,
                  double roll_deg) const {
    const cv::Vec3d axis = s_->rig.RightCenterInLeftMm() / 2;
    return FacingPose({axis[0] + dx, axis[1] + dy, distance_mm}, yaw_deg, pitch_deg, roll_deg);
  }
  ScenarioFrame& Push(const DroguePose& pose) {
    ScenarioFrame frame = defaults_;
    frame.pose = pose;
    s_->frames.push_back(frame);
    return s_->frames.back();
  }

  Scenario* s_;
  ScenarioFrame defaults_;
};

double Uniform(std::mt19937_64& rng, double low, double high) {
  return std::uniform_real_distribution<double>(low, high)(rng);
}

BackgroundOptions RandomBackground(std::mt19937_64& rng) {
  const auto& names = BackgroundImageCandidates();
  BackgroundOptions background;
  background.image = names[std::uniform_int_distribution<std::size_t>(0, names.size() - 1)(rng)];
  background.mm_per_texel = Uniform(rng, 2.5, 8);
  background.offset_mm = {Uniform(rng, -3000, 0), Uniform(rng, -3000, 0)};
  background.distance_mm = Uniform(rng, 5000, 9000);
  background.brightness = Uniform(rng, 0.5, 1.0);
  background.seed = rng();
  return background;
}

// enter-leave: the rim center's left-image column moves by 2% of the image width a frame,
// from beyond the left edge across the image until the drogue has been wholly beyond the
// right edge for ~3 frames, then back until it has been wholly inside for ~3 frames; its
// row swings by 4% of the image height. Positions are back-projected through the left lens.
void MakeEnterLeave(Builder& b) {
  constexpr double kDistanceMm = 2500;
  const StereoRig& rig = b.scenario().rig;
  const double width = rig.image_size.width, height = rig.image_size.height;
  const double radius_px = rig.K1(0, 0) * b.scenario().model.OuterRadiusMm() / kDistanceMm;
  const double step_px = 0.02 * width;
  std::vector<double> columns;
  for (double u = -radius_px - 1.5 * step_px; u - radius_px < width - 1 + 3 * step_px; u += step_px) {
    columns.push_back(u);
  }
  for (double u = columns.back() - step_px; u + radius_px > width - 1 - 3 * step_px; u -= step_px) {
    columns.push_back(u);
  }
  const cv::Vec3d axis = rig.RightCenterInLeftMm() / 2;
  for (std::size_t i = 0; i < columns.size(); ++i) {
    const double row = (height - 1) / 2 + 0.04 * height * std::sin(2 * CV_PI * i / 48);
    const cv::Vec2d xy = UndistortPixel(rig.K1, rig.D1, {columns[i], row});
    b.AddUnfitted(xy[0] * kDistanceMm - axis[0], xy[1] * kDistanceMm - axis[1], kDistanceMm);
  }
}

// occlusion: a slowly moving drogue and the probe from `kProbeBaseMm` pointing at the
// coupling center, its tip `gap` short of it along the probe; the gap shrinks from 1000 to
// 3 mm, nearly geometrically (by kShrink a frame: the closing slows down).
void MakeOcclusion(Builder& b) {
  constexpr int kFrames = 30;
  constexpr double kShrink = 0.87;
  const cv::Vec3d kProbeBaseMm = {350, 450, 300};
  const double last = std::pow(kShrink, kFrames - 1);
  for (int i = 0; i < kFrames; ++i) {
    const double t = static_cast<double>(i) / (kFrames - 1);
    ScenarioFrame& f = b.Add(20 * std::sin(2 * CV_PI * t), 15 * std::sin(CV_PI * t), 1950 - 100 * t,
                             2 * std::sin(2 * CV_PI * t), 2 * std::cos(2 * CV_PI * t), 5 * t);
    const cv::Vec3d center(CouplingCenterInLeftMm(b.scenario().model, f.pose));
    const double gap_mm = 3 + 997 * (std::pow(kShrink, i) - last) / (1 - last);
    f.probe.enabled = true;
    f.probe.base_in_left_mm = kProbeBaseMm;
    f.probe.tip_in_left_mm = center - gap_mm * cv::normalize(center - kProbeBaseMm);
  }
}

void MakePaperSweeps(Builder& b, bool horizontal, const std::vector<double>& distances,
                     const std::vector<double>& cross_offsets, int steps) {
  for (std::size_t g = 0; g < distances.size(); ++g) {
    for (double offset : horizontal ? Sweep(-200, 200, steps) : Sweep(-400, 400, steps)) {
      if (horizontal) {
        b.Add(offset, cross_offsets[g], distances[g]);
      } else {
        b.Add(cross_offsets[g], offset, distances[g]);
      }
    }
  }
}

// hard: random attitude, distance, blur, noise, gains, light and background per frame.
void MakeHard(Builder& b, std::mt19937_64& rng) {
  for (int i = 0; i < 40; ++i) {
    const double distance = Uniform(rng, 1500, 4000);
    const double dx = Uniform(rng, -400, 400), dy = Uniform(rng, -350, 350);
    const double yaw = Uniform(rng, -15, 15), pitch = Uniform(rng, -15, 15);
    ScenarioFrame& f = b.Add(dx, dy, distance, yaw, pitch, Uniform(rng, 0, 360));
    f.sensor.blur_sigma_px = Uniform(rng, 0.6, 1.5);
    f.sensor.read_noise_gray = Uniform(rng, 2, 5);
    f.sensor.shot_noise_gray = Uniform(rng, 0.05, 0.15);
    f.sensor.gain_left = Uniform(rng, 0.85, 1.15);
    f.sensor.gain_right = f.sensor.gain_left * Uniform(rng, 0.9, 1.1);
    f.lighting.direction_to_light_in_left = {Uniform(rng, -1, 1), Uniform(rng, -1, 1), -1};
    f.lighting.directional = Uniform(rng, 0.3, 1.0);
    f.lighting.ambient = Uniform(rng, 0.15, 0.5);
    f.background = RandomBackground(rng);
  }
}

const std::map<std::string, std::function<void(Builder&, std::mt19937_64&)>>& NamedBuilders() {
  static const std::map<std::string, std::function<void(Builder&, std::mt19937_64&)>> builders = {
      {"smoke",
       [](Builder& b, std::mt19937_64&) {
         b.Add(80, -60, 2000);
         b.Add(-120, 90, 1950);
       }},
      {"paper-horizontal",
       [](Builder& b, std::mt19937_64&) {
         MakePaperSweeps(b, true, {2000, 1900, 2100}, {0, -200, 200}, 11);
       }},
      {"paper-vertical",
       [](Builder& b, std::mt19937_64&) {
         MakePaperSweeps(b, false, {2000, 1900, 2100}, {0, -100, 100}, 11);
       }},
      {"paper",
       [](Builder& b, std::mt19937_64&) {
         MakePaperSweeps(b, true, {1850, 1920, 1990, 2060, 2130}, {0, -150, 150, -300, 300}, 10);
         MakePaperSweeps(b, false, {1870, 1940, 2010, 2080, 2150}, {0, -100, 100, -200, 200}, 10);
       }},
      {"paper-like",
       [](Builder& b, std::mt19937_64&) {
         b.model().wall_texture_albedo = kPaperLikeWallTextureAlbedo;
         MakePaperSweeps(b, true, {1850, 1920, 1990, 2060, 2130}, {0, -150, 150, -300, 300}, 10);
         MakePaperSweeps(b, false, {1870, 1940, 2010, 2080, 2150}, {0, -100, 100, -200, 200}, 10);
       }},
      {"offsets",
       [](Builder& b, std::mt19937_64&) {
         for (double x : {0, -200, 200, -400, 400}) b.Add(x, 0, 2000);
         for (double y : {-200, 200, -400, 400}) b.Add(0, y, 2000);
       }},
      {"hard", MakeHard},
      {"sequence",
       [](Builder& b, std::mt19937_64&) {
         constexpr int kFrames = 30;
         for (int i = 0; i < kFrames; ++i) {
           const double t = static_cast<double>(i) / (kFrames - 1);
           b.Add(150 * std::sin(2 * CV_PI * t), 80 * std::sin(CV_PI * t), 3000 - 1200 * t,
                 4 * std::sin(2 * CV_PI * t), 3 * std::cos(2 * CV_PI * t), 10 * t);
         }
       }},
      {"negatives",
       [](Builder& b, std::mt19937_64& rng) {
         for (int i = 0; i < 20; ++i) b.AddNegative().background = RandomBackground(rng);
       }},
      {"enter-leave", [](Builder& b, std::mt19937_64&) { MakeEnterLeave(b); }},
      {"fast",
       [](Builder& b, std::mt19937_64&) {
         for (int i = 0; i < 40; ++i) {
           const double t = i / 40.0;
           b.Add(230 * std::sin(2 * CV_PI * t), 80 * std::sin(4 * CV_PI * t),
                 2000 + 50 * std::sin(2 * CV_PI * t), 4 * std::sin(2 * CV_PI * t),
                 3 * std::cos(2 * CV_PI * t), 20 * t);
         }
       }},
      {"scale",
       [](Builder& b, std::mt19937_64&) {
         for (int i = 0; i < 40; ++i) {
           const double t = i / 39.0;
           const double distance = i < 30 ? 4000 * std::pow(1500.0 / 4000, i / 29.0)
                                           : 1500 * std::pow(2000.0 / 1500, (i - 29) / 10.0);
           b.Add(120 * std::sin(2 * CV_PI * t), 80 * std::sin(CV_PI * t), distance,
                 3 * std::sin(2 * CV_PI * t), 3 * std::cos(2 * CV_PI * t));
         }
       }},
      {"attitude",
       [](Builder& b, std::mt19937_64&) {
         for (int i = 0; i < 40; ++i) {
           b.Add(150 * std::sin(2 * CV_PI * i / 80), 80 * std::sin(2 * CV_PI * i / 40),
                 2200 + 100 * std::sin(2 * CV_PI * i / 60), 15 * std::sin(2 * CV_PI * i / 40),
                 15 * std::cos(2 * CV_PI * (i - 4) / 26), 1.5 * i);
         }
       }},
      {"occlusion", [](Builder& b, std::mt19937_64&) { MakeOcclusion(b); }},
  };
  return builders;
}

}  // namespace

std::vector<std::string> NamedScenarioNames() {
  std::vector<std::string> names;
  for (const auto& [name, builder] : NamedBuilders()) names.push_back(name);
  return names;
}

Scenario MakeNamedScenario(const std::string& name, std::uint64_t seed, const StereoRig& rig) {
  const auto it = NamedBuilders().find(name);
  if (it == NamedBuilders().end()) {
    std::string known;
    for (const std::string& n : NamedScenarioNames()) known += (known.empty() ? "" : ", ") + n;
    throw InputError("unknown scenario '" + name + "' (known: " + known + ")");
  }
  rig.Check();
  Scenario scenario;
  scenario.name = name;
  scenario.rig = rig;
  scenario.seed = seed;
  std::mt19937_64 rng(seed);
  ScenarioFrame defaults;
  defaults.background = RandomBackground(rng);
  defaults.background.distance_mm = 6000;
  defaults.background.brightness = 0.8;
  Builder builder(&scenario, defaults);
  it->second(builder, rng);
  return scenario;
}

namespace {

// Puts the scenario on another rig: its frames whose drogue is no longer inside both images
// of `rig` are dropped and counted in skipped_frames (a scenario file's poses were checked
// against the file's own rig).
void ReplaceRig(Scenario& scenario, const StereoRig& rig) {
  scenario.rig = rig;
  std::vector<ScenarioFrame> kept;
  for (const ScenarioFrame& f : scenario.frames) {
    if (!f.drogue_visible ||
        ProjectDrogueBoxes(rig, scenario.model, f.pose, kScenarioInsideMarginPx).inside_images) {
      kept.push_back(f);
    } else {
      ++scenario.skipped_frames;
    }
  }
  scenario.frames = kept;
}

}  // namespace

Scenario SelectScenario(const std::string& name, const std::string& file,
                        const std::optional<std::uint64_t>& seed,
                        const std::optional<StereoRig>& rig) {
  if (file.empty()) return MakeNamedScenario(name, seed.value_or(1), rig.value_or(PaperRig()));
  Scenario scenario = LoadScenarioFile(file);
  if (seed) scenario.seed = *seed;
  if (rig) ReplaceRig(scenario, *rig);
  return scenario;
}

}  // namespace drogue
