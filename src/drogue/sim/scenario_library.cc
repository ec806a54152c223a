#include "drogue/sim/scenario_library.h"

#include <cmath>
#include <functional>
#include <map>
#include <random>

#include <opencv2/calib3d.hpp>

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
  ScenarioFrame& frame(int index) { return s_->frames[index]; }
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

double LogUniform(std::mt19937_64& rng, double low, double high) {
  return std::exp(Uniform(rng, std::log(low), std::log(high)));
}

// A unit direction at `angle_deg` from `axis` (+-z), at a random azimuth.
cv::Vec3d DirectionNear(std::mt19937_64& rng, double axis_z, double min_deg, double max_deg) {
  const double angle = Uniform(rng, min_deg, max_deg) * CV_PI / 180;
  const double azimuth = Uniform(rng, 0, 2 * CV_PI);
  return {std::sin(angle) * std::cos(azimuth), std::sin(angle) * std::sin(azimuth),
          axis_z * std::cos(angle)};
}

// A random attitude and place near the paper's working range.
ScenarioFrame& AddRandomPose(Builder& b, std::mt19937_64& rng) {
  const double distance = Uniform(rng, 1700, 3000);
  const double dx = Uniform(rng, -300, 300), dy = Uniform(rng, -250, 250);
  const double yaw = Uniform(rng, -10, 10), pitch = Uniform(rng, -10, 10);
  return b.Add(dx, dy, distance, yaw, pitch, Uniform(rng, 0, 360));
}

// glare: the sun behind the rig, 5-40 deg off its axis (glints on the coupling's lip and the
// canopy, the bore partly lit), bright sky.
void MakeGlare(Builder& b, std::mt19937_64& rng) {
  RandomizeDrogueAppearance(rng, &b.model());
  for (int i = 0; i < 40; ++i) {
    ScenarioFrame& f = AddRandomPose(b, rng);
    f.background = RandomSky(rng, false);
    f.lighting = RandomSun(rng, false);
  }
}

// backlit: the sun ahead, 3-22 deg off the rig axis (often in view), a bright sky with a halo.
void MakeBacklit(Builder& b, std::mt19937_64& rng) {
  RandomizeDrogueAppearance(rng, &b.model());
  for (int i = 0; i < 40; ++i) {
    ScenarioFrame& f = AddRandomPose(b, rng);
    f.background = RandomSky(rng, false);
    f.background.horizon_gray = Uniform(rng, 230, 250);
    f.lighting = RandomSun(rng, true);
  }
}

// motion-blur: 40 frames on a figure eight at 1900..2100 mm, up to ~0.9 m/s and 20-60 deg/s of
// roll, exposure 4-10 ms.
void MakeMotionBlur(Builder& b, std::mt19937_64& rng) {
  constexpr int kFrames = 40;
  constexpr double kPeriodS = 2.0;  // of the figure eight
  const double roll_rate = Uniform(rng, 20, 60);
  auto offset = [](double t) {
    const double w = 2 * CV_PI / kPeriodS;
    return cv::Vec3d(230 * std::sin(w * t), 80 * std::sin(2 * w * t), 2000 + 100 * std::sin(w * t / 2));
  };
  for (int i = 0; i < kFrames; ++i) {
    const double t = kPeriodS * i / kFrames;
    const cv::Vec3d o = offset(t);
    ScenarioFrame& f = b.Add(o[0], o[1], o[2], 0, 0, roll_rate * t);
    constexpr double kStepS = 1e-4;
    f.velocity_mm_per_s = (offset(t + kStepS) - offset(t - kStepS)) / (2 * kStepS);
    f.angular_velocity_deg_per_s = cv::Matx33d(f.pose.rotation_left_from_drogue) * cv::Vec3d(0, 0, roll_rate);
    f.sensor.exposure_ms = Uniform(rng, 4, 10);
  }
}

// exposure: left gain 0.5..2 and the right's 0.5..2 times it (clipped to 0.25..4),
// vignetting up to 0.4: saturated white paint on the bright frames.
void MakeExposure(Builder& b, std::mt19937_64& rng) {
  for (int i = 0; i < 40; ++i) {
    ScenarioFrame& f = AddRandomPose(b, rng);
    f.sensor.gain_left = LogUniform(rng, 0.5, 2);
    f.sensor.gain_right = f.sensor.gain_left * LogUniform(rng, 0.5, 2);
    f.sensor.vignetting = Uniform(rng, 0, 0.4);
  }
}

// compressed: JPEG of quality 15..60 on both images.
void MakeCompressed(Builder& b, std::mt19937_64& rng) {
  for (int i = 0; i < 40; ++i) {
    AddRandomPose(b, rng).sensor.jpeg_quality = static_cast<int>(Uniform(rng, 15, 61));
  }
}

// realistic: one randomized drogue, 60 frames of random poses, each with a random appearance.
void MakeRealistic(Builder& b, std::mt19937_64& rng) {
  RandomizeDrogueAppearance(rng, &b.model());
  for (int i = 0; i < 60; ++i) RandomizeAppearance(rng, &AddRandomPose(b, rng));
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
      {"glare", MakeGlare},
      {"backlit", MakeBacklit},
      {"motion-blur", MakeMotionBlur},
      {"exposure", MakeExposure},
      {"compressed", MakeCompressed},
      {"realistic", MakeRealistic},
  };
  return builders;
}

}  // namespace

void RandomizeDrogueAppearance(std::mt19937_64& rng, DrogueModel* model) {
  model->panel_pattern_seed = rng() | 1;
  model->num_struts = std::uniform_int_distribution<int>(8, 16)(rng);
  model->num_bands = std::uniform_int_distribution<int>(3, 6)(rng);
  model->coupling_specular = Uniform(rng, 0.6, 0.9);
  model->coupling_roughness = Uniform(rng, 0.03, 0.08);
  model->coupling_bevel_deg = Uniform(rng, 25, 40);
  model->canopy_specular = Uniform(rng, 0.05, 0.2);
  model->canopy_roughness = Uniform(rng, 0.15, 0.35);
  model->bore_depth_mm = Uniform(rng, 30, 60);
  model->bore_albedo = Uniform(rng, 0.3, 0.6);
}

BackgroundOptions RandomSky(std::mt19937_64& rng, bool tanker) {
  BackgroundOptions sky;
  sky.type = "sky";
  sky.seed = rng() >> 33;
  sky.horizon_gray = Uniform(rng, 200, 240);
  sky.zenith_gray = Uniform(rng, 140, 190);
  sky.cloud_cover = Uniform(rng, 0, 0.6);
  sky.cloud_cell_deg = Uniform(rng, 2, 6);
  if (tanker) {
    sky.tanker_height_mm = Uniform(rng, 2500, 4000);
    sky.tanker_near_mm = Uniform(rng, 6000, 9000);
    sky.tanker_albedo = Uniform(rng, 0.3, 0.5);
  }
  return sky;
}

Lighting RandomSun(std::mt19937_64& rng, bool ahead) {
  Lighting sun;
  sun.direction_to_light_in_left = ahead ? DirectionNear(rng, 1, 3, 22) : DirectionNear(rng, -1, 5, 40);
  sun.directional = Uniform(rng, 0.8, 1.2);
  sun.ambient = Uniform(rng, 0.25, 0.5);
  sun.sun_angular_diameter_deg = 0.53;
  sun.sun_halo_gray = ahead ? Uniform(rng, 40, 120) : 0;
  return sun;
}

void RandomizeAppearance(std::mt19937_64& rng, ScenarioFrame* frame) {
  const bool ahead = Uniform(rng, 0, 1) < 0.4;
  frame->lighting = RandomSun(rng, ahead);
  if (Uniform(rng, 0, 1) < 0.75) {
    frame->background = RandomSky(rng, Uniform(rng, 0, 1) < 0.35);
  } else {
    frame->background = RandomBackground(rng);
  }
  SensorOptions& sensor = frame->sensor;
  sensor.blur_sigma_px = Uniform(rng, 0.4, 1.0);
  sensor.read_noise_gray = Uniform(rng, 1, 3);
  sensor.gain_left = LogUniform(rng, 0.6, 1.6);
  sensor.gain_right = sensor.gain_left * LogUniform(rng, 0.5, 2);
  sensor.vignetting = Uniform(rng, 0, 0.4);
  if (Uniform(rng, 0, 1) < 0.5) {
    sensor.exposure_ms = Uniform(rng, 2, 8);
    frame->velocity_mm_per_s = DirectionNear(rng, 1, 60, 90) * Uniform(rng, 100, 1000);
    frame->angular_velocity_deg_per_s = AxisInLeft(frame->pose) * Uniform(rng, -40, 40);
  }
  if (Uniform(rng, 0, 1) < 0.4) {
    sensor.focus_distance_mm = Uniform(rng, 1500, 4000);
    sensor.aperture_mm = Uniform(rng, 2, 6);
  }
  sensor.jpeg_quality = Uniform(rng, 0, 1) < 0.3 ? 0 : static_cast<int>(Uniform(rng, 20, 91));
}

std::vector<std::string> NamedScenarioNames() {
  std::vector<std::string> names;
  for (const auto& [name, builder] : NamedBuilders()) names.push_back(name);
  return names;
}

namespace {

// A scenario named `name` on `rig` with `seed` whose frames `build` adds, drawing from the
// seed's generator after the frames' default background (a random photo at 6000 mm).
Scenario BuildScenario(const std::string& name, std::uint64_t seed, const StereoRig& rig,
                       const std::function<void(Builder&, std::mt19937_64&)>& build) {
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
  build(builder, rng);
  return scenario;
}

}  // namespace

Scenario MakeNamedScenario(const std::string& name, std::uint64_t seed, const StereoRig& rig) {
  const auto it = NamedBuilders().find(name);
  if (it == NamedBuilders().end()) {
    std::string known;
    for (const std::string& n : NamedScenarioNames()) known += (known.empty() ? "" : ", ") + n;
    throw InputError("unknown scenario '" + name + "' (known: " + known + ")");
  }
  return BuildScenario(name, seed, rig, it->second);
}

const std::vector<SweepFactor>& SweepFactors() {
  static const std::vector<SweepFactor> factors = {
      {"motion-blur", "motion blur length at the coupling center, px", {0, 3, 6, 12, 24}},
      {"defocus", "defocus disc diameter at the coupling center, px", {0, 3, 6, 9, 12}},
      {"noise", "read noise sigma, gray levels", {1.5, 5, 10, 20, 40}},
      {"glare", "coupling specular reflectance", {0, 0.25, 0.5, 0.75, 1}},
      {"jpeg", "JPEG quality", {95, 60, 30, 15, 5}},
  };
  return factors;
}

const SweepFactor& FindSweepFactor(const std::string& name) {
  std::string known;
  for (const SweepFactor& f : SweepFactors()) {
    if (f.name == name) return f;
    known += (known.empty() ? "" : ", ") + f.name;
  }
  throw InputError("unknown sweep factor '" + name + "' (known: " + known + ")");
}

Scenario MakeSweepScenario(const std::string& name, double level, std::uint64_t seed,
                           const StereoRig& rig) {
  FindSweepFactor(name);
  const std::string what = "sweep " + name + ": level " + std::to_string(level);
  CheckInput(std::isfinite(level) && level >= 0, what + " must be >= 0");
  CheckInput(name != "glare" || level <= 1, what + " must be in [0, 1]");
  CheckInput(name != "jpeg" || (level >= 1 && level <= 100 && level == std::round(level)),
             what + " must be a whole quality in 1..100");
  constexpr double kExposureMs = 10;
  const double focal_px = rig.K1(0, 0);
  return BuildScenario("sweep-" + name, seed, rig, [&](Builder& b, std::mt19937_64& rng) {
    // Every random choice is drawn whatever the factor and level, so that all sweeps agree.
    for (int i = 0; i < kSweepFramesPerLevel; ++i) AddRandomPose(b, rng);
    DrogueModel glossy = b.model();
    RandomizeDrogueAppearance(rng, &glossy);
    for (int i = 0; i < kSweepFramesPerLevel; ++i) {
      ScenarioFrame& f = b.frame(i);
      const double direction = Uniform(rng, 0, 2 * CV_PI);
      const Lighting sun = RandomSun(rng, false);
      const BackgroundOptions sky = RandomSky(rng, false);
      const double z_mm = CouplingCenterInLeftMm(b.model(), f.pose).z;
      if (name == "motion-blur" && level > 0) {
        f.sensor.exposure_ms = kExposureMs;
        f.sensor.exposure_subframes = 15;
        const double speed_mm_per_s = level * z_mm / (focal_px * kExposureMs / 1000);
        f.velocity_mm_per_s =
            speed_mm_per_s * cv::Vec3d(std::cos(direction), std::sin(direction), 0);
      } else if (name == "defocus" && level > 0) {
        f.sensor.focus_distance_mm = kSweepFocusDistanceMm;
        f.sensor.aperture_mm = level / (focal_px * (1 / z_mm - 1 / kSweepFocusDistanceMm));
      } else if (name == "noise") {
        f.sensor.read_noise_gray = level;
      } else if (name == "glare") {
        f.lighting = sun;
        f.background = sky;
      } else if (name == "jpeg") {
        f.sensor.jpeg_quality = static_cast<int>(level);
      }
    }
    if (name == "glare") {
      glossy.coupling_specular = level;
      glossy.canopy_specular = 0.2 * level;
      glossy.bore_depth_mm = 0;
      b.model() = glossy;
    }
  });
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
