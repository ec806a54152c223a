#include "drogue/sim/drogue_model.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "drogue/util/error.h"

namespace drogue {
namespace {

// Rays must leave their origin by this much before a hit counts, mm.
constexpr double kMinDistanceMm = 1e-9;

std::uint64_t SplitMix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// A value in [0, 1) for an integer lattice point.
double LatticeValue(std::int64_t ix, std::int64_t iy, std::int64_t iz, std::uint64_t seed) {
  const std::uint64_t h = SplitMix64(seed ^ (static_cast<std::uint64_t>(ix) * 0x9e3779b97f4a7c15ULL) ^
                                     (static_cast<std::uint64_t>(iy) * 0xc2b2ae3d27d4eb4fULL) ^
                                     (static_cast<std::uint64_t>(iz) * 0x165667b19e3779f9ULL));
  return static_cast<double>(h >> 11) * 0x1.0p-53;
}

// Smoothly interpolated 3D value noise in [0, 1), lattice spacing 1.
double ValueNoise(const cv::Vec3d& p, std::uint64_t seed) {
  const double fx = std::floor(p[0]), fy = std::floor(p[1]), fz = std::floor(p[2]);
  const auto ix = static_cast<std::int64_t>(fx);
  const auto iy = static_cast<std::int64_t>(fy);
  const auto iz = static_cast<std::int64_t>(fz);
  auto smooth = [](double t) { return t * t * (3 - 2 * t); };
  const double wx = smooth(p[0] - fx), wy = smooth(p[1] - fy), wz = smooth(p[2] - fz);
  double value = 0;
  for (int dz = 0; dz < 2; ++dz) {
    for (int dy = 0; dy < 2; ++dy) {
      for (int dx = 0; dx < 2; ++dx) {
        const double w = (dx ? wx : 1 - wx) * (dy ? wy : 1 - wy) * (dz ? wz : 1 - wz);
        value += w * LatticeValue(ix + dx, iy + dy, iz + dz, seed);
      }
    }
  }
  return value;
}

// Two octaves (cell, cell/2) of value noise, in [0, 1).
double SurfaceTexture(const DrogueModel& model, const cv::Vec3d& p) {
  constexpr double kWeights[2] = {0.6, 0.4};
  double value = 0;
  double cell = model.texture_cell_mm;
  for (int octave = 0; octave < 2; ++octave) {
    value += kWeights[octave] * ValueNoise(p / cell, SplitMix64(model.texture_seed * 3 + octave));
    cell /= 2;
  }
  return value;
}

// The paint of the stripe `band` of the canopy panel holding `p`: a panel is one paint
// (drawn once) or striped (a paint per stripe), by hashes of (seed, panel, stripe).
double PanelAlbedo(const DrogueModel& model, const cv::Vec3d& p, int band) {
  const double spacing = 2 * CV_PI / model.num_struts;
  const double angle = std::atan2(p[1], p[0]) - spacing / 2;  // panels between the struts
  const auto panel = static_cast<std::uint64_t>(
      (static_cast<int>(std::floor(angle / spacing)) % model.num_struts + model.num_struts) %
      model.num_struts);
  const std::uint64_t panel_hash = SplitMix64(SplitMix64(model.panel_pattern_seed) ^ panel);
  const bool striped = panel_hash % 3 != 0;
  const std::uint64_t paint = striped ? SplitMix64(panel_hash ^ static_cast<std::uint64_t>(band + 1))
                                      : panel_hash >> 8;
  return kCanopyPaintAlbedos[paint % 4];
}

cv::Vec3d FaceTowards(const cv::Vec3d& normal, const cv::Vec3d& direction) {
  return normal.dot(direction) > 0 ? -normal : normal;
}

}  // namespace

bool OnStrut(const DrogueModel& model, const cv::Vec3d& p) {
  if (model.num_struts == 0) return false;
  // Struts sit half a spacing off the x and y axes, so the midline profiles of paper
  // section 2.2 cross bands, not struts.
  const double spacing = 2 * CV_PI / model.num_struts;
  const double angle = std::atan2(p[1], p[0]) - spacing / 2;
  const double delta = angle - spacing * std::round(angle / spacing);
  return std::hypot(p[0], p[1]) * std::abs(std::sin(delta)) < model.strut_width_mm / 2;
}

void DrogueModel::Check() const {
  CheckInput(rim_diameter_mm > 0, "drogue model: rim_diameter_mm must be positive");
  CheckInput(throat_diameter_mm > 0 && throat_diameter_mm < rim_diameter_mm,
             "drogue model: throat_diameter_mm must be in (0, rim_diameter_mm)");
  CheckInput(depth_mm > 0, "drogue model: depth_mm must be positive");
  CheckInput(hole_diameter_mm >= 0 && hole_diameter_mm < throat_diameter_mm,
             "drogue model: hole_diameter_mm must be in [0, throat_diameter_mm)");
  CheckInput(rim_annulus_width_mm >= 0, "drogue model: rim_annulus_width_mm must be >= 0");
  CheckInput(num_bands >= 1, "drogue model: num_bands must be >= 1");
  CheckInput(num_struts >= 0, "drogue model: num_struts must be >= 0");
  CheckInput(strut_width_mm >= 0, "drogue model: strut_width_mm must be >= 0");
  for (const auto& [value, name] : {std::pair{light_albedo, "light_albedo"},
                                    {dark_albedo, "dark_albedo"}, {face_albedo, "face_albedo"},
                                    {hole_albedo, "hole_albedo"}}) {
    CheckInput(value >= 0 && value <= 1, std::string("drogue model: ") + name + " must be in [0, 1]");
  }
  CheckInput(texture_contrast >= 0 && texture_contrast < 1,
             "drogue model: texture_contrast must be in [0, 1)");
  CheckInput(texture_cell_mm > 0, "drogue model: texture_cell_mm must be positive");
  CheckInput(wall_texture_albedo >= 0 && wall_texture_albedo <= 0.5,
             "drogue model: wall_texture_albedo must be in [0, 0.5]");
  CheckInput(panel_pattern_seed == 0 || num_struts >= 1,
             "drogue model: panel_pattern_seed needs num_struts >= 1 (the ribs between panels)");
  for (const auto& [value, name] : {std::pair{coupling_specular, "coupling_specular"},
                                    {canopy_specular, "canopy_specular"},
                                    {bore_albedo, "bore_albedo"}}) {
    CheckInput(value >= 0 && value <= 1, std::string("drogue model: ") + name + " must be in [0, 1]");
  }
  for (const auto& [value, name] : {std::pair{coupling_roughness, "coupling_roughness"},
                                    {canopy_roughness, "canopy_roughness"}}) {
    CheckInput(value > 0 && value <= 1, std::string("drogue model: ") + name + " must be in (0, 1]");
  }
  CheckInput(coupling_bevel_deg >= 0 && coupling_bevel_deg <= 60,
             "drogue model: coupling_bevel_deg must be in [0, 60]");
  CheckInput(bore_depth_mm >= 0 && bore_depth_mm <= 1000,
             "drogue model: bore_depth_mm must be in [0, 1000]");
}

cv::Point3d CouplingCenterInLeftMm(const DrogueModel& model, const DroguePose& pose) {
  const cv::Vec3d p =
      pose.rotation_left_from_drogue * cv::Vec3d(0, 0, model.depth_mm) + pose.rim_center_in_left_mm;
  return {p[0], p[1], p[2]};
}

cv::Vec3d AxisInLeft(const DroguePose& pose) {
  return pose.rotation_left_from_drogue * cv::Vec3d(0, 0, 1);
}

DroguePose FacingPose(cv::Vec3d rim_center_in_left_mm, double yaw_deg, double pitch_deg,
                      double roll_deg) {
  const double y = yaw_deg * CV_PI / 180, p = pitch_deg * CV_PI / 180, r = roll_deg * CV_PI / 180;
  const cv::Matx33d ry(std::cos(y), 0, std::sin(y), 0, 1, 0, -std::sin(y), 0, std::cos(y));
  const cv::Matx33d rx(1, 0, 0, 0, std::cos(p), -std::sin(p), 0, std::sin(p), std::cos(p));
  const cv::Matx33d rz(std::cos(r), -std::sin(r), 0, std::sin(r), std::cos(r), 0, 0, 0, 1);
  DroguePose pose;
  pose.rotation_left_from_drogue = ry * rx * rz;
  pose.rim_center_in_left_mm = rim_center_in_left_mm;
  return pose;
}

std::vector<cv::Point3d> OutlinePointsInLeftMm(const DrogueModel& model, const DroguePose& pose,
                                               int points_per_circle) {
  std::vector<cv::Point3d> points;
  points.reserve(2 * points_per_circle);
  for (const auto& [radius, z] : {std::pair{model.OuterRadiusMm(), 0.0},
                                  {model.ThroatRadiusMm(), model.depth_mm}}) {
    for (int i = 0; i < points_per_circle; ++i) {
      const double a = 2 * CV_PI * i / points_per_circle;
      const cv::Vec3d p = pose.rotation_left_from_drogue *
                              cv::Vec3d(radius * std::cos(a), radius * std::sin(a), z) +
                          pose.rim_center_in_left_mm;
      points.emplace_back(p[0], p[1], p[2]);
    }
  }
  return points;
}

DrogueHit IntersectDrogue(const DrogueModel& model, const cv::Vec3d& o, const cv::Vec3d& d) {
  DrogueHit best;
  best.distance_mm = std::numeric_limits<double>::infinity();
  auto consider = [&](DrogueSurface surface, double t, const cv::Vec3d& normal) {
    if (t <= kMinDistanceMm || t >= best.distance_mm) return;
    best.surface = surface;
    best.distance_mm = t;
    best.point_in_drogue_mm = o + t * d;
    best.normal_in_drogue = FaceTowards(normal, d);
  };
  const double rim = model.RimRadiusMm();
  const double outer = model.OuterRadiusMm();
  const double throat = model.ThroatRadiusMm();
  const double depth = model.depth_mm;

  if (d[2] != 0) {
    // Rim annulus, plane z = 0.
    const double t_rim = -o[2] / d[2];
    const double r2_rim = std::pow(o[0] + t_rim * d[0], 2) + std::pow(o[1] + t_rim * d[1], 2);
    if (r2_rim >= rim * rim && r2_rim <= outer * outer) {
      consider(DrogueSurface::kRimAnnulus, t_rim, {0, 0, -1});
    }
    // Coupling face, plane z = depth.
    const double t_face = (depth - o[2]) / d[2];
    const double r2_face = std::pow(o[0] + t_face * d[0], 2) + std::pow(o[1] + t_face * d[1], 2);
    if (r2_face <= throat * throat) consider(DrogueSurface::kCouplingFace, t_face, {0, 0, -1});
  }

  // Funnel: x^2 + y^2 = (rim - k z)^2 for 0 <= z <= depth.
  const double k = (rim - throat) / depth;
  const double c0 = rim - k * o[2];
  const double c1 = -k * d[2];
  const double a = d[0] * d[0] + d[1] * d[1] - c1 * c1;
  const double b = 2 * (o[0] * d[0] + o[1] * d[1] - c0 * c1);
  const double c = o[0] * o[0] + o[1] * o[1] - c0 * c0;
  double roots[2];
  int num_roots = 0;
  if (std::abs(a) < 1e-15) {
    if (b != 0) roots[num_roots++] = -c / b;
  } else {
    const double discriminant = b * b - 4 * a * c;
    if (discriminant >= 0) {
      // Numerically stable pair of roots.
      const double q = -0.5 * (b + std::copysign(std::sqrt(discriminant), b));
      roots[num_roots++] = q / a;
      if (q != 0) roots[num_roots++] = c / q;
    }
  }
  for (int i = 0; i < num_roots; ++i) {
    const cv::Vec3d p = o + roots[i] * d;
    if (p[2] < 0 || p[2] > depth) continue;
    consider(DrogueSurface::kFunnel, roots[i], cv::normalize(cv::Vec3d(p[0], p[1], k * (rim - k * p[2]))));
  }

  if (best.surface == DrogueSurface::kNone) return DrogueHit{};
  best.albedo = DrogueAlbedo(model, best.surface, best.point_in_drogue_mm);
  const cv::Vec3d& p = best.point_in_drogue_mm;
  if (best.surface == DrogueSurface::kCouplingFace) {
    const double r = std::hypot(p[0], p[1]);
    best.in_hole = r < model.hole_diameter_mm / 2;
    best.specular = best.in_hole ? 0 : model.coupling_specular;
    best.roughness = model.coupling_roughness;
    if (model.coupling_bevel_deg > 0 && !best.in_hole && r > 0) {
      const double hole = model.hole_diameter_mm / 2;
      const double tilt = model.coupling_bevel_deg * CV_PI / 180 *
                          (2 * (r - hole) / (throat - hole) - 1);
      const cv::Vec3d radial(p[0] / r, p[1] / r, 0);
      best.normal_in_drogue = FaceTowards(
          cv::Vec3d(0, 0, -std::cos(tilt)) + std::sin(tilt) * radial, d);
    }
  } else {
    best.specular = model.canopy_specular;
    best.roughness = model.canopy_roughness;
  }
  return best;
}

BoreHit IntersectBore(const DrogueModel& model, const cv::Vec3d& e, const cv::Vec3d& d,
                      const cv::Vec3d& light) {
  const double radius = model.hole_diameter_mm / 2;
  const double bottom = model.depth_mm + model.bore_depth_mm;
  BoreHit hit;
  // Wall x^2 + y^2 = radius^2: the positive root from inside the circle.
  const double a = d[0] * d[0] + d[1] * d[1];
  const double b = e[0] * d[0] + e[1] * d[1];
  const double c = e[0] * e[0] + e[1] * e[1] - radius * radius;
  const double t_wall = a > 0 ? (-b + std::sqrt(std::max(0.0, b * b - a * c))) / a
                              : std::numeric_limits<double>::infinity();
  const double t_bottom = d[2] > 0 ? (bottom - e[2]) / d[2] : std::numeric_limits<double>::infinity();
  if (t_bottom <= t_wall) {
    hit.point_in_drogue_mm = e + t_bottom * d;
    hit.normal_in_drogue = {0, 0, -1};
  } else {
    hit.point_in_drogue_mm = e + t_wall * d;
    const cv::Vec3d& q = hit.point_in_drogue_mm;
    hit.normal_in_drogue = cv::normalize(cv::Vec3d(-q[0], -q[1], 0));
  }
  const cv::Vec3d& q = hit.point_in_drogue_mm;
  if (light[2] < 0 && hit.normal_in_drogue.dot(light) > 0) {
    const double t_out = (model.depth_mm - q[2]) / light[2];
    hit.lit = std::hypot(q[0] + t_out * light[0], q[1] + t_out * light[1]) <= radius;
  }
  return hit;
}

double DrogueAlbedo(const DrogueModel& model, DrogueSurface surface, const cv::Vec3d& p) {
  double albedo = 0;
  switch (surface) {
    case DrogueSurface::kNone:
      return 0;
    case DrogueSurface::kCouplingFace:
      if (std::hypot(p[0], p[1]) < model.hole_diameter_mm / 2) return model.hole_albedo;
      albedo = model.face_albedo;
      break;
    case DrogueSurface::kRimAnnulus:
      albedo = OnStrut(model, p) ? model.dark_albedo : model.light_albedo;
      break;
    case DrogueSurface::kFunnel: {
      const int band = std::min(static_cast<int>(p[2] / model.depth_mm * model.num_bands),
                                model.num_bands - 1);
      if (OnStrut(model, p)) {
        albedo = model.dark_albedo;
      } else if (model.panel_pattern_seed != 0) {
        albedo = PanelAlbedo(model, p, band);
      } else {
        albedo = band % 2 == 1 ? model.dark_albedo : model.light_albedo;
      }
      albedo += model.wall_texture_albedo * (2 * SurfaceTexture(model, p) - 1);
      break;
    }
  }
  if (model.texture_contrast > 0) {
    albedo *= 1 + model.texture_contrast * (2 * SurfaceTexture(model, p) - 1);
  }
  return std::clamp(albedo, 0.0, 1.0);
}

}  // namespace drogue
