#include "drogue/sim/renderer.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <filesystem>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "drogue/util/error.h"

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

// Bilinear sample of the mirrored-tiled photo at plane point (x, y), mm.
float SampleBackground(const Background& background, double x_mm, double y_mm) {
  const cv::Mat& texture = background.texture;
  const double u = (x_mm - background.offset_mm[0]) / background.mm_per_texel - 0.5;
  const double v = (y_mm - background.offset_mm[1]) / background.mm_per_texel - 0.5;
  const double fu = std::floor(u), fv = std::floor(v);
  const double a = u - fu, b = v - fv;
  const auto iu = static_cast<std::int64_t>(fu), iv = static_cast<std::int64_t>(fv);
  const int u0 = Mirror(iu, texture.cols), u1 = Mirror(iu + 1, texture.cols);
  const float* row0 = texture.ptr<float>(Mirror(iv, texture.rows));
  const float* row1 = texture.ptr<float>(Mirror(iv + 1, texture.rows));
  return static_cast<float>((1 - b) * ((1 - a) * row0[u0] + a * row0[u1]) +
                            b * ((1 - a) * row1[u0] + a * row1[u1]));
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
  const ProbeOptions* probe = nullptr; // null: no probe
  const Background* background = nullptr;
};

// Lambertian radiance of a surface of `albedo` whose normal makes cos = `cosine` with the
// direction to the light, gray levels.
float Shade(const CameraScene& scene, double albedo, double cosine) {
  return static_cast<float>(255 * albedo * (scene.ambient + scene.directional * std::max(0.0, cosine)));
}

// Radiance (gray levels) along the ray through normalized coordinates (x, y): the nearest of
// the probe, the drogue (if `test_drogue`) and the background.
float Trace(const CameraScene& scene, double x, double y, bool test_drogue) {
  const cv::Vec3d d_left = scene.left_from_camera * cv::Vec3d(x, y, 1);
  const double length = cv::norm(d_left);
  const cv::Vec3d unit = d_left / length;
  const double t_background =
      d_left[2] > 0 ? (scene.background->distance_mm - scene.center_in_left_mm[2]) / d_left[2]
                    : std::numeric_limits<double>::infinity();
  double nearest_mm = t_background * length;
  std::optional<float> radiance;
  if (scene.probe != nullptr) {
    const ProbeHit hit = IntersectProbe(*scene.probe, scene.center_in_left_mm, unit);
    if (hit.hit && hit.distance_mm < nearest_mm) {
      nearest_mm = hit.distance_mm;
      radiance = Shade(scene, scene.probe->albedo, hit.normal_in_left.dot(scene.light_in_left));
    }
  }
  if (test_drogue && scene.model != nullptr) {
    const DrogueHit hit = IntersectDrogue(*scene.model, scene.center_in_drogue_mm,
                                          scene.drogue_from_left * unit);
    if (hit.surface != DrogueSurface::kNone && hit.distance_mm < nearest_mm) {
      return Shade(scene, hit.albedo, hit.normal_in_drogue.dot(scene.light_in_drogue));
    }
  }
  if (radiance) return *radiance;
  if (!std::isfinite(t_background) || t_background < 0) return 0;
  const cv::Vec3d p = scene.center_in_left_mm + t_background * d_left;
  return SampleBackground(*scene.background, p[0], p[1]);
}

// Renders one camera. Pixels inside `box` test the drogue, with up to supersampling^2 rays;
// every pixel tests the probe.
cv::Mat RenderCamera(const CameraScene& scene, const PixelRays& rays, cv::Rect box,
                     int supersampling) {
  const cv::Size size = rays.size;
  const int s = supersampling;
  // The ray through the subpixel (i, j) of pixel (u, v): the bilinear interpolation of the
  // pixel rays (within ~1e-8 px of the lens inverse), refined by two iterations of it.
  auto sample = [&](int u, int v, int i, int j) {
    const double pu = u + (i + 0.5) / s - 0.5, pv = v + (j + 0.5) / s - 0.5;
    const int u0 = std::clamp(static_cast<int>(std::floor(pu)), 0, size.width - 2);
    const int v0 = std::clamp(static_cast<int>(std::floor(pv)), 0, size.height - 2);
    const double a = pu - u0, b = pv - v0;
    const cv::Vec2d* r0 = rays.xy.ptr<cv::Vec2d>(v0) + u0;
    const cv::Vec2d* r1 = rays.xy.ptr<cv::Vec2d>(v0 + 1) + u0;
    const cv::Vec2d start = (1 - b) * ((1 - a) * r0[0] + a * r0[1]) + b * ((1 - a) * r1[0] + a * r1[1]);
    const cv::Vec2d xy = IterateUndistortion(rays.K, rays.D, {pu, pv}, start, 2);
    return Trace(scene, xy[0], xy[1], true);
  };
  cv::Mat radiance(size, CV_32FC1);
  cv::parallel_for_(cv::Range(0, size.height), [&](const cv::Range& rows) {
    for (int v = rows.start; v < rows.end; ++v) {
      const cv::Vec2d* xy = rays.xy.ptr<cv::Vec2d>(v);
      float* out = radiance.ptr<float>(v);
      for (int u = 0; u < size.width; ++u) {
        if (!box.contains({u, v}) || s == 1) {
          out[u] = Trace(scene, xy[u][0], xy[u][1], box.contains({u, v}));
          continue;
        }
        // The corners of the subpixel grid first; the whole grid only where they disagree.
        const float corners[4] = {sample(u, v, 0, 0), sample(u, v, s - 1, 0),
                                  sample(u, v, 0, s - 1), sample(u, v, s - 1, s - 1)};
        const auto [low, high] = std::minmax({corners[0], corners[1], corners[2], corners[3]});
        if (high - low <= kSmoothGray) {
          out[u] = (corners[0] + corners[1] + corners[2] + corners[3]) / 4;
          continue;
        }
        double sum = 0;
        for (int j = 0; j < s; ++j) {
          for (int i = 0; i < s; ++i) {
            const bool corner = (i == 0 || i == s - 1) && (j == 0 || j == s - 1);
            sum += corner ? corners[(i == s - 1) + 2 * (j == s - 1)] : sample(u, v, i, j);
          }
        }
        out[u] = static_cast<float>(sum / (s * s));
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

cv::Mat ProceduralTexture(std::uint64_t seed) {
  constexpr int kSize = 512;
  cv::RNG rng(seed);
  cv::Mat texture = cv::Mat::zeros(kSize, kSize, CV_32F);
  for (int cell = 64; cell >= 4; cell /= 2) {
    cv::Mat coarse(kSize / cell, kSize / cell, CV_32F), fine;
    rng.fill(coarse, cv::RNG::UNIFORM, 0.0, 1.0);
    cv::resize(coarse, fine, texture.size(), 0, 0, cv::INTER_CUBIC);
    texture += fine * (cell / 64.0);
  }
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
  background.distance_mm = options.distance_mm;
  background.mm_per_texel = options.mm_per_texel;
  background.offset_mm = options.offset_mm;
  const std::string procedural = "procedural texture (seed " + std::to_string(options.seed) + ")";
  if (!options.image.empty()) {
    const std::string path = options.image.find('/') == std::string::npos
                                 ? OpenCvSamplesDir() + "/" + options.image
                                 : options.image;
    const cv::Mat gray =
        std::filesystem::exists(path) ? cv::imread(path, cv::IMREAD_GRAYSCALE) : cv::Mat();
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
                         const ProbeOptions& probe) {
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
  if (probe.enabled) left.probe = &probe;
  right = left;
  right.center_in_left_mm = rig.RightCenterInLeftMm();
  right.left_from_camera = rig.R.t();
  cv::Rect box_left, box_right;
  // Only a box fully in front of the camera may be supersampled; otherwise one ray a pixel.
  bool in_front_left = true, in_front_right = true;
  if (pose) {
    const DrogueBoxes boxes = ProjectDrogueBoxes(rig, model, *pose);
    frame.box_left_px = boxes.left_px;
    frame.box_right_px = boxes.right_px;
    frame.inside_images = boxes.inside_images;
    for (const cv::Point3d& p : OutlinePointsInLeftMm(model, *pose, 36)) {
      in_front_left = in_front_left && p.z > kMinDepthMm;
      in_front_right = in_front_right && (rig.R * cv::Vec3d(p) + rig.T_mm)[2] > kMinDepthMm;
    }
    box_left = TestBox(boxes.left_px, in_front_left, options.box_margin_px, rig.image_size);
    box_right = TestBox(boxes.right_px, in_front_right, options.box_margin_px, rig.image_size);

    const cv::Matx33d drogue_from_left = pose->rotation_left_from_drogue.t();
    for (CameraScene* scene : {&left, &right}) {
      scene->model = &model;
      scene->drogue_from_left = drogue_from_left;
      scene->center_in_drogue_mm =
          drogue_from_left * (scene->center_in_left_mm - pose->rim_center_in_left_mm);
      scene->light_in_drogue = drogue_from_left * scene->light_in_left;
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
  frame.left_radiance = RenderCamera(left, *CachedPixelRays(rig.image_size, rig.K1, rig.D1),
                                     box_left, in_front_left ? options.supersampling : 1);
  frame.right_radiance = RenderCamera(right, *CachedPixelRays(rig.image_size, rig.K2, rig.D2),
                                      box_right, in_front_right ? options.supersampling : 1);
  frame.left_radiance.convertTo(frame.left, CV_8U);
  frame.right_radiance.convertTo(frame.right, CV_8U);
  return frame;
}

}  // namespace drogue
