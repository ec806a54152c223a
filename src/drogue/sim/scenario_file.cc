#include "drogue/sim/scenario_file.h"

#include <cmath>
#include <filesystem>
#include <iomanip>
#include <limits>
#include <optional>
#include <sstream>

#include "drogue/camera/calibration_import.h"
#include "drogue/camera/calibration_io.h"
#include "drogue/util/error.h"
#include "drogue/util/file.h"

namespace drogue {
namespace {

// A closed range of values a key accepts.
struct Range {
  double min, max;
};

// Any number read: far beyond every real position (mm), angle or gain.
constexpr Range kAnyNumber = {-1e9, 1e9};
// Seeds: the non-negative ints (FileStorage holds no larger integer).
constexpr Range kSeed = {0, 2147483647};
// Frames of one file (a sweep's steps, the poses listed).
constexpr Range kFrames = {1, 100000};

// "model." -> "model": a map's key from the prefix of its keys ("" for the top level).
std::string Section(const std::string& prefix) {
  return prefix.empty() ? prefix : prefix.substr(0, prefix.size() - 1);
}

// Reading of scenario files: every error names the file and the key.
class FileReader {
 public:
  explicit FileReader(std::string path) : path_(std::move(path)) {}

  [[noreturn]] void Fail(const std::string& key, const std::string& problem) const {
    throw InputError(path_ + ": key '" + key + "' " + problem);
  }
  const cv::FileNode& Required(const cv::FileNode& node, const std::string& key) const {
    if (node.empty() || node.isNone()) Fail(key, "is missing");
    return node;
  }
  double Number(const cv::FileNode& node, const std::string& key,
                Range range = kAnyNumber) const {
    Required(node, key);
    if (!node.isReal() && !node.isInt()) Fail(key, "must be a number");
    const double number = static_cast<double>(node);
    if (!(number >= range.min && number <= range.max)) {
      std::ostringstream text;
      text << std::setprecision(12) << "must be in [" << range.min << ", " << range.max << "]";
      Fail(key, text.str());
    }
    return number;
  }
  // An integer key: also refuses a fraction.
  long long Integer(const cv::FileNode& node, const std::string& key, Range range) const {
    const double number = Number(node, key, range);
    if (number != std::floor(number)) Fail(key, "must be an integer");
    return static_cast<long long>(number);
  }
  // The key `name` of the map `parent` (empty if absent; `section` names the map as a key,
  // "" at the top level). FileNode::operator[] asserts on anything but a map.
  cv::FileNode Child(const cv::FileNode& parent, const char* name,
                     const std::string& section) const {
    if (parent.empty() || parent.isNone()) return cv::FileNode();
    if (!parent.isMap()) Fail(section, "must be a map of keys");
    return parent[name];
  }
  // Integer fields take their type's range unless given a narrower one.
  template <typename T>
  void Optional(const cv::FileNode& parent, const char* name, const std::string& prefix,
                T* value, std::optional<Range> range = std::nullopt) const {
    const cv::FileNode node = Child(parent, name, Section(prefix));
    if (node.empty() || node.isNone()) return;
    const std::string key = prefix + name;
    if constexpr (std::is_same_v<T, bool>) {
      *value = Number(node, key) != 0;
    } else if constexpr (std::is_same_v<T, std::uint64_t>) {
      *value = static_cast<T>(Integer(node, key, range.value_or(kSeed)));
    } else if constexpr (std::is_integral_v<T>) {
      *value = static_cast<T>(Integer(node, key,
                       range.value_or(Range{static_cast<double>(std::numeric_limits<int>::min()),
                                            static_cast<double>(std::numeric_limits<int>::max())})));
    } else {
      *value = static_cast<T>(Number(node, key, range.value_or(kAnyNumber)));
    }
  }
  template <int N>
  cv::Vec<double, N> Vector(const cv::FileNode& node, const std::string& key) const {
    Required(node, key);
    if (!node.isSeq() || static_cast<int>(node.size()) != N) {
      Fail(key, "must be a list of " + std::to_string(N) + " numbers");
    }
    cv::Vec<double, N> v;
    for (int i = 0; i < N; ++i) v[i] = Number(node[i], key + "[" + std::to_string(i) + "]");
    return v;
  }
  template <int N>
  void OptionalVector(const cv::FileNode& parent, const char* name, const std::string& prefix,
                      cv::Vec<double, N>* value) const {
    const cv::FileNode node = Child(parent, name, Section(prefix));
    if (!node.empty() && !node.isNone()) *value = Vector<N>(node, prefix + name);
  }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

void ReadModel(const FileReader& r, const cv::FileNode& n, DrogueModel* m) {
  const std::string p = "model.";
  r.Optional(n, "rim_diameter_mm", p, &m->rim_diameter_mm);
  r.Optional(n, "throat_diameter_mm", p, &m->throat_diameter_mm);
  r.Optional(n, "depth_mm", p, &m->depth_mm);
  r.Optional(n, "hole_diameter_mm", p, &m->hole_diameter_mm);
  r.Optional(n, "rim_annulus_width_mm", p, &m->rim_annulus_width_mm);
  r.Optional(n, "num_bands", p, &m->num_bands, Range{1, 1000});
  r.Optional(n, "num_struts", p, &m->num_struts, Range{0, 1000});
  r.Optional(n, "strut_width_mm", p, &m->strut_width_mm);
  r.Optional(n, "light_albedo", p, &m->light_albedo);
  r.Optional(n, "dark_albedo", p, &m->dark_albedo);
  r.Optional(n, "face_albedo", p, &m->face_albedo);
  r.Optional(n, "hole_albedo", p, &m->hole_albedo);
  r.Optional(n, "texture_contrast", p, &m->texture_contrast);
  r.Optional(n, "wall_texture_albedo", p, &m->wall_texture_albedo);
  r.Optional(n, "texture_cell_mm", p, &m->texture_cell_mm);
  r.Optional(n, "texture_seed", p, &m->texture_seed);
  r.Optional(n, "panel_pattern_seed", p, &m->panel_pattern_seed);
  r.Optional(n, "coupling_specular", p, &m->coupling_specular);
  r.Optional(n, "coupling_roughness", p, &m->coupling_roughness);
  r.Optional(n, "coupling_bevel_deg", p, &m->coupling_bevel_deg);
  r.Optional(n, "canopy_specular", p, &m->canopy_specular);
  r.Optional(n, "canopy_roughness", p, &m->canopy_roughness);
  r.Optional(n, "bore_depth_mm", p, &m->bore_depth_mm);
  r.Optional(n, "bore_albedo", p, &m->bore_albedo);
}

void ReadSensor(const FileReader& r, const cv::FileNode& n, SensorOptions* s) {
  const std::string p = "sensor.";
  r.Optional(n, "enabled", p, &s->enabled);
  r.Optional(n, "blur_sigma_px", p, &s->blur_sigma_px, Range{0, 100});
  r.Optional(n, "gain_left", p, &s->gain_left);
  r.Optional(n, "gain_right", p, &s->gain_right);
  r.Optional(n, "read_noise_gray", p, &s->read_noise_gray);
  r.Optional(n, "shot_noise_gray", p, &s->shot_noise_gray);
  r.Optional(n, "exposure_ms", p, &s->exposure_ms);
  r.Optional(n, "exposure_subframes", p, &s->exposure_subframes, Range{3, 15});
  r.Optional(n, "focus_distance_mm", p, &s->focus_distance_mm);
  r.Optional(n, "aperture_mm", p, &s->aperture_mm);
  r.Optional(n, "vignetting", p, &s->vignetting);
  r.Optional(n, "jpeg_quality", p, &s->jpeg_quality, Range{0, 100});
}

void ReadLighting(const FileReader& r, const cv::FileNode& n, Lighting* l) {
  const std::string p = "lighting.";
  r.OptionalVector<3>(n, "direction_to_light", p, &l->direction_to_light_in_left);
  r.Optional(n, "directional", p, &l->directional);
  r.Optional(n, "ambient", p, &l->ambient);
  r.Optional(n, "sun_angular_diameter_deg", p, &l->sun_angular_diameter_deg);
  r.Optional(n, "sun_gray", p, &l->sun_gray);
  r.Optional(n, "sun_halo_gray", p, &l->sun_halo_gray);
  r.Optional(n, "sun_halo_deg", p, &l->sun_halo_deg);
}

void ReadBackground(const FileReader& r, const cv::FileNode& n, BackgroundOptions* b) {
  const std::string p = "background.";
  for (const auto& [name, value] : {std::pair{"image", &b->image}, {"type", &b->type}}) {
    const cv::FileNode node = r.Child(n, name, "background");
    if (node.empty() || node.isNone()) continue;
    if (!node.isString()) r.Fail(p + name, "must be a string");
    *value = static_cast<std::string>(node);
  }
  r.Optional(n, "distance_mm", p, &b->distance_mm);
  r.Optional(n, "mm_per_texel", p, &b->mm_per_texel);
  r.OptionalVector<2>(n, "offset_mm", p, &b->offset_mm);
  r.Optional(n, "brightness", p, &b->brightness);
  r.Optional(n, "seed", p, &b->seed);
  r.Optional(n, "horizon_gray", p, &b->horizon_gray);
  r.Optional(n, "zenith_gray", p, &b->zenith_gray);
  r.Optional(n, "cloud_cover", p, &b->cloud_cover);
  r.Optional(n, "cloud_gray", p, &b->cloud_gray);
  r.Optional(n, "cloud_cell_deg", p, &b->cloud_cell_deg);
  r.Optional(n, "tanker_height_mm", p, &b->tanker_height_mm);
  r.Optional(n, "tanker_near_mm", p, &b->tanker_near_mm);
  r.Optional(n, "tanker_far_mm", p, &b->tanker_far_mm);
  r.Optional(n, "tanker_half_width_mm", p, &b->tanker_half_width_mm);
  r.Optional(n, "tanker_albedo", p, &b->tanker_albedo);
}

// The `probe` block: present = enabled; base_mm and tip_mm are required.
void ReadProbe(const FileReader& r, const cv::FileNode& n, ProbeOptions* probe) {
  if (n.empty() || n.isNone()) return;
  const std::string p = "probe.";
  probe->enabled = true;
  probe->base_in_left_mm = r.Vector<3>(r.Child(n, "base_mm", "probe"), p + "base_mm");
  probe->tip_in_left_mm = r.Vector<3>(r.Child(n, "tip_mm", "probe"), p + "tip_mm");
  r.Optional(n, "radius_mm", p, &probe->radius_mm);
  r.Optional(n, "albedo", p, &probe->albedo);
}

// The motion keys of a pose or of the sweep (ScenarioFrame's velocities).
ScenarioFrame WithMotion(const FileReader& r, const cv::FileNode& n, const std::string& prefix,
                         ScenarioFrame frame) {
  r.OptionalVector<3>(n, "velocity_mm_s", prefix, &frame.velocity_mm_per_s);
  r.OptionalVector<3>(n, "angular_velocity_deg_s", prefix, &frame.angular_velocity_deg_per_s);
  return frame;
}

// Adds the frame unless the drogue would leave an image.
void AddFilePose(Scenario* s, const ScenarioFrame& defaults, const DroguePose& pose, bool visible) {
  ScenarioFrame frame = defaults;
  frame.pose = pose;
  frame.drogue_visible = visible;
  if (visible && !ProjectDrogueBoxes(s->rig, s->model, pose, kScenarioInsideMarginPx).inside_images) {
    ++s->skipped_frames;
    return;
  }
  s->frames.push_back(frame);
}

// The `poses` list: one frame per entry.
void ReadPoses(const FileReader& r, const cv::FileNode& poses, const ScenarioFrame& defaults,
               Scenario* s) {
  if (!poses.isSeq()) r.Fail("poses", "must be a list");
  if (poses.size() > kFrames.max) r.Fail("poses", "has more than 100000 entries");
  for (int i = 0; i < static_cast<int>(poses.size()); ++i) {
    const cv::FileNode p = poses[i];
    const std::string prefix = "poses[" + std::to_string(i) + "].";
    double yaw = 0, pitch = 0, roll = 0;
    bool visible = true;
    r.Optional(p, "yaw_deg", prefix, &yaw);
    r.Optional(p, "pitch_deg", prefix, &pitch);
    r.Optional(p, "roll_deg", prefix, &roll);
    r.Optional(p, "visible", prefix, &visible);
    AddFilePose(s, WithMotion(r, p, prefix, defaults),
                FacingPose(r.Vector<3>(r.Child(p, "position_mm", Section(prefix)),
                                      prefix + "position_mm"),
                           yaw, pitch, roll),
                visible);
  }
}

// The `sweep` block: `steps` rim centers evenly spaced from start_mm to end_mm (both included).
void ReadSweep(const FileReader& r, const cv::FileNode& sweep, const ScenarioFrame& defaults,
               Scenario* s) {
  const cv::Vec3d start = r.Vector<3>(r.Child(sweep, "start_mm", "sweep"), "sweep.start_mm");
  const cv::Vec3d end = r.Vector<3>(r.Child(sweep, "end_mm", "sweep"), "sweep.end_mm");
  const int count =
      static_cast<int>(r.Integer(r.Child(sweep, "steps", "sweep"), "sweep.steps", kFrames));
  double yaw = 0, pitch = 0, roll = 0;
  r.Optional(sweep, "yaw_deg", "sweep.", &yaw);
  r.Optional(sweep, "pitch_deg", "sweep.", &pitch);
  r.Optional(sweep, "roll_deg", "sweep.", &roll);
  const ScenarioFrame moving = WithMotion(r, sweep, "sweep.", defaults);
  for (int i = 0; i < count; ++i) {
    const double f = count == 1 ? 0 : static_cast<double>(i) / (count - 1);
    AddFilePose(s, moving, FacingPose(start + f * (end - start), yaw, pitch, roll), true);
  }
}

}  // namespace

Scenario LoadScenarioFile(const std::string& path) {
  CheckRegularFile(path, "scenario file");
  const FileReader r(path);
  const cv::FileStorage fs = OpenFileStorage(path, "scenario");
  const cv::FileNode root = fs.root();
  Scenario s;
  s.name = std::filesystem::path(path).stem().string();
  try {
    const cv::FileNode name = root["name"];
    if (!name.empty() && !name.isNone()) s.name = static_cast<std::string>(name);
    r.Optional(root, "seed", "", &s.seed);
    const cv::FileNode calibration = root["calibration"];
    if (!calibration.empty() && !calibration.isNone()) {
      if (!calibration.isString()) r.Fail("calibration", "must be a file name");
      const std::filesystem::path file = static_cast<std::string>(calibration);
      s.rig = LoadAnyCalibration(
          (file.is_absolute() ? file : std::filesystem::path(path).parent_path() / file).string());
    }
    ReadModel(r, root["model"], &s.model);
    r.Optional(root["render"], "supersampling", "render.", &s.render.supersampling);
    r.Optional(root["render"], "box_margin_px", "render.", &s.render.box_margin_px);
    ScenarioFrame defaults;
    ReadSensor(r, root["sensor"], &defaults.sensor);
    ReadLighting(r, root["lighting"], &defaults.lighting);
    ReadBackground(r, root["background"], &defaults.background);
    ReadProbe(r, root["probe"], &defaults.probe);
    try {
      s.model.Check();
      s.render.Check();
      defaults.sensor.Check();
      defaults.lighting.Check();
      defaults.background.Check();
      defaults.probe.Check();
    } catch (const InputError& e) {
      throw InputError(path + ": " + e.what());
    }

    const cv::FileNode poses = root["poses"];
    const cv::FileNode sweep = root["sweep"];
    const bool has_poses = !poses.empty() && !poses.isNone();
    const bool has_sweep = !sweep.empty() && !sweep.isNone();
    if (has_poses == has_sweep) r.Fail("poses", "or 'sweep' (exactly one of them) is required");
    if (has_poses) {
      ReadPoses(r, poses, defaults, &s);
    } else {
      ReadSweep(r, sweep, defaults, &s);
    }
    if (s.frames.empty()) {
      r.Fail(has_poses ? "poses" : "sweep",
             "gives no frame to render (every pose puts the drogue outside an image)");
    }
  } catch (const cv::Exception& e) {
    throw InputError(path + ": " + e.err);
  }
  return s;
}

}  // namespace drogue
