#include "drogue/sim/renderer.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <filesystem>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>

#include <opencv2/imgproc.hpp>

#include "drogue/util/error.h"
#include "drogue/util/image_io.h"

#ifndef DROGUE_OPENCV_SAMPLES_DIR
#define DROGUE_OPENCV_SAMPLES_DIR "/usr/share/doc/opencv-doc/examples/data"
#endif

namespace drogue {
namespace {

// Pixels whose corner rays differ by at most this are smooth: the mean of the corner rays
// stands for the full subpixel grid, gray levels.
constexpr float kSmoothGray = 2;

// A drogue point must be this far in front of a camera for its image box to be trusted, mm.
constexpr double kMinDepthMm = 1;

using Distortion = cv::Vec<double, 5>;

// `iterations` of the fixed-point iteration of cv::undistortPoints (plumb-bob model) for
// the raw pixel `pixel_px`, from `start`; returns the last iterate and, in *change, the last step.
cv::Vec2d IterateUndistortion(const cv::Matx33d& K, const Distortion& D, cv::Point2d pixel_px,
                              cv::Vec2d start, int iterations, double* change = nullptr) {
  const double yd = (pixel_px.y - K(1, 2)) / K(1, 1);
  const double xd = (pixel_px.x - K(0, 2) - K(0, 1) * yd) / K(0, 0);
  double x = start[0], y = start[1];
  for (int i = 0; i < iterations; ++i) {
    const double r2 = x * x + y * y;
    const double radial = 1 + r2 * (D[0] + r2 * (D[1] + r2 * D[4]));
    const double dx = 2 * D[2] * x * y + D[3] * (r2 + 2 * x * x);
    const double dy = D[2] * (r2 + 2 * y * y) + 2 * D[3] * x * y;
    const double x_next = (xd - dx) / radial, y_next = (yd - dy) / radial;
    if (change != nullptr) *change = std::abs(x_next - x) + std::abs(y_next - y);
    x = x_next;
    y = y_next;
  }
  return {x, y};
}

// The normalized ray coordinates of every pixel center of one camera.
struct PixelRays {
  cv::Size size;
  cv::Matx33d K;
  Distortion D;
  cv::Mat xy;  // size.height x size.width, CV_64FC2
};

std::shared_ptr<const PixelRays> CachedPixelRays(cv::Size size, const cv::Matx33d& K,
                                                 const Distortion& D) {
  static std::mutex mutex;
  static std::deque<std::shared_ptr<const PixelRays>> cache;  // the last few cameras
  std::lock_guard<std::mutex> lock(mutex);
  for (const auto& rays : cache) {
    if (rays->size == size && rays->K == K && rays->D == D) return rays;
  }
  auto rays = std::make_shared<PixelRays>();
  rays->size = size;
  rays->K = K;
  rays->D = D;
  rays->xy.create(size, CV_64FC2);
  cv::parallel_for_(cv::Range(0, size.height), [&](const cv::Range& rows) {
    for (int v = rows.start; v < rows.end; ++v) {
      cv::Vec2d* xy = rays->xy.ptr<cv::Vec2d>(v);
      for (int u = 0; u < size.width; ++u) xy[u] = UndistortPixel(K, D, {1.0 * u, 1.0 * v});
    }
  });
  cache.push_back(rays);
  if (cache.size() > 4) cache.pop_front();
  return rays;
}

int Mirror(std::int64_t i, int n) {
  if (i >= 0 && i < n) return static_cast<int>(i);
  std::int64_t m = i % (2 * static_cast<std::int64_t>(n));
  if (m < 0) m += 2 * n;
  return static_cast<int>(m < n ? m : 2 * n - 1 - m);
}

// Bilinear sample of the mirrored-tiled CV_32FC1 `texture` at texel position (u, v), where
// integer positions are texel centers.
float SampleTexture(const cv::Mat& texture, double u, double v) {
  const double fu = std::floor(u), fv = std::floor(v);
  const double a = u - fu, b = v - fv;
  const auto iu = static_cast<std::int64_t>(fu), iv = static_cast<std::int64_t>(fv);
  const int u0 = Mirror(iu, texture.cols), u1 = Mirror(iu + 1, texture.cols);
  const float* row0 = texture.ptr<float>(Mirror(iv, texture.rows));
  const float* row1 = texture.ptr<float>(Mirror(iv + 1, texture.rows));
  return static_cast<float>((1 - b) * ((1 - a) * row0[u0] + a * row0[u1]) +
                            b * ((1 - a) * row1[u0] + a * row1[u1]));
}

// The photo at plane point (x, y), mm.
float SampleBackground(const Background& background, double x_mm, double y_mm) {
  return SampleTexture(background.texture,
                       (x_mm - background.offset_mm[0]) / background.mm_per_texel - 0.5,
                       (y_mm - background.offset_mm[1]) / background.mm_per_texel - 0.5);
}

// What one camera sees: its center and orientation, the drogue and the light.
struct CameraScene {
  cv::Vec3d center_in_left_mm;
  cv::Matx33d left_from_camera;
  const DrogueModel* model = nullptr;  // null: no drogue
  cv::Matx33d drogue_from_left;
  cv::Vec3d center_in_drogue_mm;
  cv::Vec3d light_in_drogue;           // unit, towards the light
  cv::Vec3d light_in_left;             // unit, towards the light
  double ambient = 0, directional = 0;
  const Lighting* lighting = nullptr;
  const ProbeOptions* probe = nullptr; // null: no probe
  const Background* background = nullptr;
};

// What a ray brings back: its radiance (gray levels) and the inverse z of its hit in the
// camera frame (1/mm; 0 for the sky).
struct RaySample {
  float radiance = 0;
  float inverse_depth = 0;
};

// Texels of the cloud noise's coarsest cell (the 512-texel texture spans 32 cells, so its
// mirror lines, 16 cells off the axis, stay outside the view).
constexpr int kCloudCellTexels = 16;
// The tanker's panel texture: mm per texel, and its seams (every kSeamMm along x and z,
// kSeamWidthMm wide, at kSeamAlbedoFactor of the panels' albedo).
constexpr double kTankerMmPerTexel = 20;
constexpr double kSeamMm = 1200, kSeamWidthMm = 15, kSeamAlbedoFactor = 0.5;

// Lambertian radiance of a surface of `albedo` whose normal makes cos = `cosine` with the
// direction to the light, gray levels.
float Shade(const CameraScene& scene, double albedo, double cosine) {
  return static_cast<float>(255 * albedo * (scene.ambient + scene.directional * std::max(0.0, cosine)));
}

// The specular lobe (renderer.h) of a surface with unit normal `n` seen from `to_viewer`
// under the light `to_light` (all unit, one frame), gray levels.
double Specular(const CameraScene& scene, double reflectance, double roughness,
                const cv::Vec3d& n, const cv::Vec3d& to_viewer, const cv::Vec3d& to_light) {
  if (n.dot(to_light) <= 0) return 0;
  const double cosine = n.dot(cv::normalize(to_viewer + to_light));
  if (cosine <= 0) return 0;
  const double sun_radius = scene.lighting->sun_angular_diameter_deg / 2 * CV_PI / 180;
  const double m2 = roughness * roughness + sun_radius * sun_radius / 4;
  const double c2 = cosine * cosine;
  const double lobe = std::exp(-(1 - c2) / (c2 * m2)) / (CV_PI * m2 * c2 * c2);
  return 255 * reflectance * scene.directional * lobe / (4 * std::max(0.1, n.dot(to_viewer)));
}

// The sky (renderer.h) in the unit direction `unit` of the left frame, gray levels.
float SkyRadiance(const CameraScene& scene, const cv::Vec3d& unit) {
  const BackgroundOptions& o = scene.background->options;
  const Lighting& light = *scene.lighting;
  const double angle_to_sun_deg =
      std::acos(std::clamp(unit.dot(scene.light_in_left), -1.0, 1.0)) * 180 / CV_PI;
  if (angle_to_sun_deg < light.sun_angular_diameter_deg / 2) return static_cast<float>(light.sun_gray);
  const double elevation_deg = std::asin(std::clamp(-unit[1], -1.0, 1.0)) * 180 / CV_PI;
  double gray = o.horizon_gray +
                (o.zenith_gray - o.horizon_gray) * std::clamp(elevation_deg / 30, 0.0, 1.0);
  if (o.cloud_cover > 0) {
    const double texels_per_deg = kCloudCellTexels / o.cloud_cell_deg;
    const double azimuth_deg = std::atan2(unit[0], unit[2]) * 180 / CV_PI;
    const double center = scene.background->texture.cols / 2.0;
    const double noise = SampleTexture(scene.background->texture, center + azimuth_deg * texels_per_deg,
                                       center + elevation_deg * texels_per_deg);
    // The noise is equalized (uniform in [0, 1]): above 1 - cover is cloud, soft-edged.
    const double density = std::clamp((noise - (1 - o.cloud_cover)) / 0.1, 0.0, 1.0);
    gray += density * (o.cloud_gray - gray);
  }
  if (light.sun_halo_gray > 0) gray += light.sun_halo_gray * std::exp(-angle_to_sun_deg / light.sun_halo_deg);
  return static_cast<float>(gray);
}

// The tanker's underside along the ray `d_left` (z = 1 in the camera) from the camera, if
// it is hit.
std::optional<RaySample> TraceTanker(const CameraScene& scene, const cv::Vec3d& d_left) {
  const BackgroundOptions& o = scene.background->options;
  if (o.tanker_height_mm <= 0 || d_left[1] >= 0) return std::nullopt;
  const double t = (-o.tanker_height_mm - scene.center_in_left_mm[1]) / d_left[1];
  const cv::Vec3d p = scene.center_in_left_mm + t * d_left;
  if (p[2] < o.tanker_near_mm || p[2] > o.tanker_far_mm || std::abs(p[0]) > o.tanker_half_width_mm) {
    return std::nullopt;
  }
  auto on_seam = [](double mm) {
    return std::abs(mm - kSeamMm * std::round(mm / kSeamMm)) < kSeamWidthMm / 2;
  };
  double albedo = o.tanker_albedo * (0.7 + 0.6 * SampleTexture(scene.background->tanker_texture,
                                                                p[0] / kTankerMmPerTexel,
                                                                p[2] / kTankerMmPerTexel));
  if (on_seam(p[0]) || on_seam(p[2])) albedo *= kSeamAlbedoFactor;
  // Its normal faces down (+y): lit by the ambient, and by the light only from below.
  const double radiance =
      255 * albedo * (scene.ambient + scene.directional * std::max(0.0, scene.light_in_left[1]));
  return RaySample{static_cast<float>(radiance), static_cast<float>(1 / t)};
}

// The drogue's radiance at `hit` seen along the unit drogue-frame ray `d_drogue`: Lambertian
// shading, the specular lobe, the bore behind the hole (renderer.h).
float ShadeDrogue(const CameraScene& scene, const DrogueHit& hit, const cv::Vec3d& d_drogue,
                  double* distance_mm) {
  const DrogueModel& model = *scene.model;
  if (hit.in_hole && model.bore_depth_mm > 0) {
    const BoreHit bore = IntersectBore(model, hit.point_in_drogue_mm, d_drogue, scene.light_in_drogue);
    *distance_mm = cv::norm(bore.point_in_drogue_mm - scene.center_in_drogue_mm);
    const double sun = bore.lit ? scene.directional * bore.normal_in_drogue.dot(scene.light_in_drogue) : 0;
    return static_cast<float>(255 * (model.hole_albedo * scene.ambient + model.bore_albedo * sun));
  }
  float radiance = Shade(scene, hit.albedo, hit.normal_in_drogue.dot(scene.light_in_drogue));
  if (hit.specular > 0) {
    radiance += static_cast<float>(Specular(scene, hit.specular, hit.roughness, hit.normal_in_drogue,
                                            -d_drogue, scene.light_in_drogue));
  }
  return radiance;
}

// What the ray through normalized coordinates (x, y) sees: the nearest of the probe, the
// drogue (if `test_drogue`) and the background.
RaySample Trace(const CameraScene& scene, double x, double y, bool test_drogue) {
  const cv::Vec3d d_left = scene.left_from_camera * cv::Vec3d(x, y, 1);
  const double length = cv::norm(d_left);
  const cv::Vec3d unit = d_left / length;
  const double t_background =
      d_left[2] > 0 ? (scene.background->distance_mm - scene.center_in_left_mm[2]) / d_left[2]
                    : std::numeric_limits<double>::infinity();
  const bool sky = scene.background->options.type == "sky";
  std::optional<RaySample> behind;  // the tanker, if the ray meets it
  if (sky) behind = TraceTanker(scene, d_left);
  double nearest_mm = sky ? (behind ? length / behind->inverse_depth
                                    : std::numeric_limits<double>::infinity())
                          : t_background * length;
  std::optional<RaySample> sample;
  if (scene.probe != nullptr) {
    const ProbeHit hit = IntersectProbe(*scene.probe, scene.center_in_left_mm, unit);
    if (hit.hit && hit.distance_mm < nearest_mm) {
      nearest_mm = hit.distance_mm;
      sample = RaySample{Shade(scene, scene.probe->albedo, hit.normal_in_left.dot(scene.light_in_left)),
                         static_cast<float>(length / hit.distance_mm)};
    }
  }
  if (test_drogue && scene.model != nullptr) {
    const cv::Vec3d d_drogue = scene.drogue_from_left * unit;
    const DrogueHit hit = IntersectDrogue(*scene.model, scene.center_in_drogue_mm, d_drogue);
    if (hit.surface != DrogueSurface::kNone && hit.distance_mm < nearest_mm) {
      double distance_mm = hit.distance_mm;
      const float radiance = ShadeDrogue(scene, hit, d_drogue, &distance_mm);
      return {radiance, static_cast<float>(length / distance_mm)};
    }
  }
  if (sample) return *sample;
  if (sky) return behind ? *behind : RaySample{SkyRadiance(scene, unit), 0};
  if (!std::isfinite(t_background) || t_background < 0) return {};
  const cv::Vec3d p = scene.center_in_left_mm + t_background * d_left;
  return {SampleBackground(*scene.background, p[0], p[1]), static_cast<float>(1 / t_background)};
}

// Renders one camera. Pixels inside `box` test the drogue, with up to supersampling^2 rays;
// with several `scenes` (the sub-frames of the exposure: the drogue's poses) instead one ray
// per sub-frame, each through its own subpixel position (spread so that time and position
// do not correlate), the pixel being their mean. Every pixel tests the probe.
// `inverse_depth` (if not null) gets each pixel center ray's in the middle scene.
cv::Mat RenderCamera(const std::vector<CameraScene>& scenes, const PixelRays& rays, cv::Rect box,
                     int supersampling, cv::Mat* inverse_depth) {
  const cv::Size size = rays.size;
  const int s = supersampling;
  const CameraScene& middle = scenes[scenes.size() / 2];
  // The ray through the subpixel position (u + x - 0.5, v + y - 0.5), x and y in [0, 1): the
  // bilinear interpolation of the pixel rays (within ~1e-8 px of the lens inverse), refined
  // by two iterations of it.
  auto sample_at = [&](const CameraScene& scene, int u, int v, double x, double y) {
    const double pu = u + x - 0.5, pv = v + y - 0.5;
    const int u0 = std::clamp(static_cast<int>(std::floor(pu)), 0, size.width - 2);
    const int v0 = std::clamp(static_cast<int>(std::floor(pv)), 0, size.height - 2);
    const double a = pu - u0, b = pv - v0;
    const cv::Vec2d* r0 = rays.xy.ptr<cv::Vec2d>(v0) + u0;
    const cv::Vec2d* r1 = rays.xy.ptr<cv::Vec2d>(v0 + 1) + u0;
    const cv::Vec2d start = (1 - b) * ((1 - a) * r0[0] + a * r0[1]) + b * ((1 - a) * r1[0] + a * r1[1]);
    const cv::Vec2d xy = IterateUndistortion(rays.K, rays.D, {pu, pv}, start, 2);
    return Trace(scene, xy[0], xy[1], true).radiance;
  };
  // The subpixel (i, j) of the supersampling grid.
  auto sample = [&](const CameraScene& scene, int u, int v, int i, int j) {
    return sample_at(scene, u, v, (i + 0.5) / s, (j + 0.5) / s);
  };
  // The supersampled pixel (u, v) in one scene: the corners of the subpixel grid first; the
  // whole grid only where they disagree.
  auto pixel = [&](const CameraScene& scene, int u, int v, const cv::Vec2d& xy) -> float {
    if (s == 1) return Trace(scene, xy[0], xy[1], true).radiance;
    const float corners[4] = {sample(scene, u, v, 0, 0), sample(scene, u, v, s - 1, 0),
                              sample(scene, u, v, 0, s - 1), sample(scene, u, v, s - 1, s - 1)};
    const auto [low, high] = std::minmax({corners[0], corners[1], corners[2], corners[3]});
    if (high - low <= kSmoothGray) return (corners[0] + corners[1] + corners[2] + corners[3]) / 4;
    double sum = 0;
    for (int j = 0; j < s; ++j) {
      for (int i = 0; i < s; ++i) {
        const bool corner = (i == 0 || i == s - 1) && (j == 0 || j == s - 1);
        sum += corner ? corners[(i == s - 1) + 2 * (j == s - 1)] : sample(scene, u, v, i, j);
      }
    }
    return static_cast<float>(sum / (s * s));
  };
  cv::Mat radiance(size, CV_32FC1);
  if (inverse_depth != nullptr) inverse_depth->create(size, CV_32FC1);
  cv::parallel_for_(cv::Range(0, size.height), [&](const cv::Range& rows) {
    for (int v = rows.start; v < rows.end; ++v) {
      const cv::Vec2d* xy = rays.xy.ptr<cv::Vec2d>(v);
      float* out = radiance.ptr<float>(v);
      float* depth = inverse_depth != nullptr ? inverse_depth->ptr<float>(v) : nullptr;
      for (int u = 0; u < size.width; ++u) {
        const bool in_box = box.contains({u, v});
        if (depth != nullptr) depth[u] = Trace(middle, xy[u][0], xy[u][1], in_box).inverse_depth;
        if (!in_box) {
          out[u] = Trace(middle, xy[u][0], xy[u][1], false).radiance;
          continue;
        }
        if (scenes.size() == 1) {
          out[u] = pixel(scenes[0], u, v, xy[u]);
          continue;
        }
        // Sub-frame k at the subpixel (frac(0.5 + k g), frac(0.5 + k h)), g and h the golden
        // and silver ratios' fractions: additive low-discrepancy sequences, evenly spread
        // and uncorrelated with the time order k.
        const int n = static_cast<int>(scenes.size());
        double sum = 0;
        for (int k = 0; k < n; ++k) {
          double unused;
          sum += sample_at(scenes[k], u, v, std::modf(0.5 + k * 0.6180339887498949, &unused),
                           std::modf(0.5 + k * 0.4142135623730950, &unused));
        }
        out[u] = static_cast<float>(sum / n);
      }
    }
  });
  return radiance;
}

bool Inside(const cv::Rect2d& box, cv::Size size, double margin_px) {
  return box.x >= margin_px && box.y >= margin_px &&
         box.x + box.width <= size.width - 1 - margin_px &&
         box.y + box.height <= size.height - 1 - margin_px;
}

// The integer pixel box to test for the drogue: `box` grown by the margin, clipped to the
// image; the whole image when the box cannot be trusted (drogue not in front of the camera).
cv::Rect TestBox(const cv::Rect2d& box, bool in_front, double margin_px, cv::Size size) {
  if (!in_front) return {0, 0, size.width, size.height};
  const double x0 = std::max(0.0, std::floor(box.x - margin_px));
  const double y0 = std::max(0.0, std::floor(box.y - margin_px));
  const double x1 = std::min(size.width - 1.0, std::ceil(box.x + box.width + margin_px));
  const double y1 = std::min(size.height - 1.0, std::ceil(box.y + box.height + margin_px));
  if (x1 < x0 || y1 < y0) return {};
  return {static_cast<int>(x0), static_cast<int>(y0), static_cast<int>(x1 - x0) + 1,
          static_cast<int>(y1 - y0) + 1};
}

constexpr int kTextureSize = 512;

// Octaves of uniform noise on cells from `coarsest` down to 4 texels, each weighted by its
// cell size (kTextureSize^2, CV_32F, not normalized).
cv::Mat OctaveNoise(cv::RNG& rng, int coarsest) {
  cv::Mat texture = cv::Mat::zeros(kTextureSize, kTextureSize, CV_32F);
  for (int cell = coarsest; cell >= 4; cell /= 2) {
    cv::Mat coarse(kTextureSize / cell, kTextureSize / cell, CV_32F), fine;
    rng.fill(coarse, cv::RNG::UNIFORM, 0.0, 1.0);
    cv::resize(coarse, fine, texture.size(), 0, 0, cv::INTER_CUBIC);
    texture += fine * (cell / static_cast<double>(coarsest));
  }
  return texture;
}

cv::Mat ProceduralTexture(std::uint64_t seed) {
  constexpr int kSize = kTextureSize;
  cv::RNG rng(seed);
  cv::Mat texture = OctaveNoise(rng, 64);
  for (int i = 0; i < 40; ++i) {
    const cv::Point corner(rng.uniform(0, kSize), rng.uniform(0, kSize));
    const cv::Size extent(rng.uniform(8, 96), rng.uniform(8, 96));
    cv::rectangle(texture, cv::Rect(corner, extent), cv::Scalar(rng.uniform(0.0, 2.0)), cv::FILLED);
  }
  cv::normalize(texture, texture, 0, 255, cv::NORM_MINMAX);
  return texture;
}

}  // namespace

cv::Vec2d UndistortPixel(const cv::Matx33d& K, const cv::Vec<double, 5>& D, cv::Point2d pixel_px) {
  const double yd = (pixel_px.y - K(1, 2)) / K(1, 1);
  cv::Vec2d xy((pixel_px.x - K(0, 2) - K(0, 1) * yd) / K(0, 0), yd);
  // Converges linearly (by ~2 |k1| r^2 a step); stop when the step is below 1e-15.
  for (int i = 0; i < 10; ++i) {
    double change = 0;
    xy = IterateUndistortion(K, D, pixel_px, xy, 5, &change);
    if (change < 1e-15) break;
  }
  return xy;
}

void BackgroundOptions::Check() const {
  CheckInput(distance_mm > 0 && std::isfinite(distance_mm),
             "background: distance_mm must be positive");
  CheckInput(mm_per_texel > 0 && std::isfinite(mm_per_texel),
             "background: mm_per_texel must be positive");
  CheckInput(std::isfinite(offset_mm[0]) && std::isfinite(offset_mm[1]),
             "background: offset_mm must be finite");
  CheckInput(brightness > 0 && std::isfinite(brightness),
             "background: brightness must be positive");
  CheckInput(type == "photo" || type == "sky", "background: type must be photo or sky");
  for (const auto& [value, name] : {std::pair{horizon_gray, "horizon_gray"},
                                    {zenith_gray, "zenith_gray"}, {cloud_gray, "cloud_gray"}}) {
    CheckInput(value >= 0 && value <= 1000, std::string("background: ") + name + " must be in [0, 1000]");
  }
  CheckInput(cloud_cover >= 0 && cloud_cover <= 1, "background: cloud_cover must be in [0, 1]");
  CheckInput(cloud_cell_deg > 0 && cloud_cell_deg <= 90, "background: cloud_cell_deg must be in (0, 90]");
  CheckInput(tanker_height_mm >= 0 && std::isfinite(tanker_height_mm),
             "background: tanker_height_mm must be >= 0");
  CheckInput(tanker_near_mm > 0 && tanker_far_mm > tanker_near_mm && std::isfinite(tanker_far_mm),
             "background: tanker_near_mm and tanker_far_mm must satisfy 0 < near < far");
  CheckInput(tanker_half_width_mm > 0 && std::isfinite(tanker_half_width_mm),
             "background: tanker_half_width_mm must be positive");
  CheckInput(tanker_albedo >= 0 && tanker_albedo <= 1, "background: tanker_albedo must be in [0, 1]");
}

std::string OpenCvSamplesDir() { return DROGUE_OPENCV_SAMPLES_DIR; }

const std::vector<std::string>& BackgroundImageCandidates() {
  static const std::vector<std::string> names = {
      "building.jpg", "home.jpg",  "stuff.jpg", "fruits.jpg",  "baboon.jpg",
      "aero1.jpg",    "board.jpg", "graf1.png", "leuvenA.jpg", "messi5.jpg"};
  return names;
}

Background MakeBackground(const BackgroundOptions& options) {
  options.Check();
  Background background;
  background.options = options;
  background.distance_mm = options.distance_mm;
  background.mm_per_texel = options.mm_per_texel;
  background.offset_mm = options.offset_mm;
  const std::string procedural = "procedural texture (seed " + std::to_string(options.seed) + ")";
  if (options.type == "sky") {
    cv::RNG rng(options.seed);
    cv::Mat noise;
    cv::normalize(OctaveNoise(rng, kCloudCellTexels), noise, 0, 255, cv::NORM_MINMAX);
    noise.convertTo(noise, CV_8U);
    cv::equalizeHist(noise, noise);
    noise.convertTo(background.texture, CV_32F, 1 / 255.0);
    ProceduralTexture(options.seed + 1).convertTo(background.tanker_texture, CV_32F, 1 / 255.0);
    background.message = "sky (seed " + std::to_string(options.seed) + ")";
    return background;
  }
  if (!options.image.empty()) {
    const std::string path = options.image.find('/') == std::string::npos
                                 ? OpenCvSamplesDir() + "/" + options.image
                                 : options.image;
    // A missing photograph falls back to the procedural texture; one that is there must be
    // a readable image within ReadGrayImage's limits.
    const cv::Mat gray = std::filesystem::exists(path) ? ReadGrayImage(path) : cv::Mat();
    if (!gray.empty()) {
      gray.convertTo(background.texture, CV_32F, options.brightness);
      background.message = "background " + path;
      return background;
    }
    background.message = "background " + path + " not found: " + procedural;
  } else {
    background.message = "background " + procedural;
  }
  background.texture = ProceduralTexture(options.seed) * options.brightness;
  return background;
}

void Lighting::Check() const {
  CheckInput(std::isfinite(cv::norm(direction_to_light_in_left)) &&
                 cv::norm(direction_to_light_in_left) > 0,
             "lighting: direction_to_light must be a finite non-zero vector");
  CheckInput(directional >= 0 && std::isfinite(directional), "lighting: directional must be >= 0");
  CheckInput(ambient >= 0 && std::isfinite(ambient), "lighting: ambient must be >= 0");
  CheckInput(sun_angular_diameter_deg >= 0 && sun_angular_diameter_deg <= 10,
             "lighting: sun_angular_diameter_deg must be in [0, 10]");
  CheckInput(sun_gray >= 0 && sun_gray <= 1e6, "lighting: sun_gray must be in [0, 1e6]");
  CheckInput(sun_halo_gray >= 0 && sun_halo_gray <= 1e6, "lighting: sun_halo_gray must be in [0, 1e6]");
  CheckInput(sun_halo_deg > 0 && sun_halo_deg <= 90, "lighting: sun_halo_deg must be in (0, 90]");
}

void RenderOptions::Check() const {
  CheckInput(supersampling >= 1 && supersampling <= 16,
             "render: supersampling must be in [1, 16]");
  CheckInput(box_margin_px >= 0 && std::isfinite(box_margin_px),
             "render: box_margin_px must be >= 0");
}

DrogueBoxes ProjectDrogueBoxes(const StereoRig& rig, const DrogueModel& model,
                               const DroguePose& pose, double margin_px) {
  const std::vector<cv::Point3d> outline = OutlinePointsInLeftMm(model, pose);
  DrogueBoxes boxes;
  boxes.left_px = BoundingBoxPx(ProjectToLeft(rig, outline));
  boxes.right_px = BoundingBoxPx(ProjectToRight(rig, outline));
  bool in_front = true;
  for (const cv::Point3d& p : outline) {
    const cv::Vec3d in_right = rig.R * cv::Vec3d(p) + rig.T_mm;
    in_front = in_front && p.z > kMinDepthMm && in_right[2] > kMinDepthMm;
  }
  boxes.inside_images = in_front && Inside(boxes.left_px, rig.image_size, margin_px) &&
                        Inside(boxes.right_px, rig.image_size, margin_px);
  return boxes;
}

StereoFrame RenderStereo(const RenderOptions& options, const StereoRig& rig,
                         const DrogueModel& model, const std::optional<DroguePose>& pose,
                         const Background& background, const Lighting& lighting,
                         const ProbeOptions& probe, const std::vector<DroguePose>& exposure_poses) {
  options.Check();
  rig.Check();
  model.Check();
  lighting.Check();
  probe.Check();
  CheckInput(!background.texture.empty() && background.texture.type() == CV_32FC1,
             "render: background texture must be a non-empty CV_32FC1 image");

  StereoFrame frame;
  frame.message = background.message;
  CameraScene left, right;
  left.center_in_left_mm = {0, 0, 0};
  left.left_from_camera = cv::Matx33d::eye();
  left.background = &background;
  left.light_in_left = cv::normalize(lighting.direction_to_light_in_left);
  left.ambient = lighting.ambient;
  left.directional = lighting.directional;
  left.lighting = &lighting;
  if (probe.enabled) left.probe = &probe;
  right = left;
  right.center_in_left_mm = rig.RightCenterInLeftMm();
  right.left_from_camera = rig.R.t();
  std::vector<CameraScene> lefts = {left}, rights = {right};
  cv::Rect box_left, box_right;
  // Only a box fully in front of the camera may be supersampled; otherwise one ray a pixel.
  bool in_front_left = true, in_front_right = true;
  if (pose) {
    const DrogueBoxes boxes = ProjectDrogueBoxes(rig, model, *pose);
    frame.box_left_px = boxes.left_px;
    frame.box_right_px = boxes.right_px;
    frame.inside_images = boxes.inside_images;
    const std::vector<DroguePose> poses =
        exposure_poses.empty() ? std::vector<DroguePose>{*pose} : exposure_poses;
    lefts.clear();
    rights.clear();
    for (const DroguePose& sub : poses) {
      bool front_left = true, front_right = true;
      for (const cv::Point3d& p : OutlinePointsInLeftMm(model, sub, 36)) {
        front_left = front_left && p.z > kMinDepthMm;
        front_right = front_right && (rig.R * cv::Vec3d(p) + rig.T_mm)[2] > kMinDepthMm;
      }
      const DrogueBoxes sub_boxes = ProjectDrogueBoxes(rig, model, sub);
      box_left |= TestBox(sub_boxes.left_px, front_left, options.box_margin_px, rig.image_size);
      box_right |= TestBox(sub_boxes.right_px, front_right, options.box_margin_px, rig.image_size);
      in_front_left = in_front_left && front_left;
      in_front_right = in_front_right && front_right;

      const cv::Matx33d drogue_from_left = sub.rotation_left_from_drogue.t();
      for (auto [scene, scenes] : {std::pair{left, &lefts}, {right, &rights}}) {
        scene.model = &model;
        scene.drogue_from_left = drogue_from_left;
        scene.center_in_drogue_mm =
            drogue_from_left * (scene.center_in_left_mm - sub.rim_center_in_left_mm);
        scene.light_in_drogue = drogue_from_left * scene.light_in_left;
        scenes->push_back(scene);
      }
    }

    GroundTruthRow truth;
    truth.center_in_left_mm = CouplingCenterInLeftMm(model, *pose);
    truth.center_px = ProjectToLeft(rig, {truth.center_in_left_mm})[0];
    truth.axis_in_left = AxisInLeft(*pose);
    const cv::Point2d& c = truth.center_px;
    if (truth.center_in_left_mm.z > kMinDepthMm && c.x >= 0 && c.y >= 0 &&
        c.x <= rig.image_size.width - 1 && c.y <= rig.image_size.height - 1) {
      frame.ground_truth = truth;
    }
  }
  frame.left_radiance = RenderCamera(lefts, *CachedPixelRays(rig.image_size, rig.K1, rig.D1),
                                     box_left, in_front_left ? options.supersampling : 1,
                                     options.depth_maps ? &frame.left_inverse_depth : nullptr);
  frame.right_radiance = RenderCamera(rights, *CachedPixelRays(rig.image_size, rig.K2, rig.D2),
                                      box_right, in_front_right ? options.supersampling : 1,
                                      options.depth_maps ? &frame.right_inverse_depth : nullptr);
  frame.left_radiance.convertTo(frame.left, CV_8U);
  frame.right_radiance.convertTo(frame.right, CV_8U);
  return frame;
}

}  // namespace drogue
