#include "drogue/sim/probe.h"

#include <cmath>

#include "drogue/util/error.h"

namespace drogue {
namespace {

// Rays must leave their origin by this much before a hit counts, mm.
constexpr double kMinDistanceMm = 1e-9;

bool Finite(const cv::Vec3d& v) {
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

}  // namespace

void ProbeOptions::Check() const {
  if (!enabled) return;
  CheckInput(Finite(base_in_left_mm), "probe: base_mm must be finite");
  CheckInput(Finite(tip_in_left_mm), "probe: tip_mm must be finite");
  CheckInput(radius_mm > 0 && std::isfinite(radius_mm), "probe: radius_mm must be positive");
  CheckInput(cv::norm(tip_in_left_mm - base_in_left_mm) > radius_mm,
             "probe: tip_mm must be farther than radius_mm from base_mm");
  CheckInput(albedo >= 0 && albedo <= 1, "probe: albedo must be in [0, 1]");
}

ProbeHit IntersectProbe(const ProbeOptions& probe, const cv::Vec3d& origin_in_left_mm,
                        const cv::Vec3d& direction_in_left) {
  const double r = probe.radius_mm;
  const cv::Vec3d axis = probe.tip_in_left_mm - probe.base_in_left_mm;
  const double length = cv::norm(axis);
  const cv::Vec3d a = axis / length;
  const double cylinder_end = length - r;  // axial coordinate of the cylinder's end and the sphere's center
  const cv::Vec3d& d = direction_in_left;
  const cv::Vec3d w = origin_in_left_mm - probe.base_in_left_mm;
  const double wa = w.dot(a), da = d.dot(a);
  const cv::Vec3d w_perp = w - wa * a, d_perp = d - da * a;

  ProbeHit best;
  auto consider = [&](double t, const cv::Vec3d& normal) {
    if (t > kMinDistanceMm && (!best.hit || t < best.distance_mm)) {
      best.hit = true;
      best.distance_mm = t;
      best.normal_in_left = normal;
    }
  };
  // Cylinder: |w_perp + t d_perp| = r, with the axial coordinate in [0, cylinder_end].
  const double A = d_perp.dot(d_perp), b = w_perp.dot(d_perp), c = w_perp.dot(w_perp) - r * r;
  if (A > 1e-18 && b * b - A * c >= 0) {
    const double root = std::sqrt(b * b - A * c);
    for (double t : {(-b - root) / A, (-b + root) / A}) {
      const double s = wa + t * da;
      if (s >= 0 && s <= cylinder_end) consider(t, (w_perp + t * d_perp) / r);
    }
  }
  // Hemispherical tip: |q + t d| = r around the sphere center, on its front half.
  const cv::Vec3d q = w - cylinder_end * a;
  const double bq = q.dot(d), cq = q.dot(q) - r * r;
  if (bq * bq - cq >= 0) {
    const double root = std::sqrt(bq * bq - cq);
    for (double t : {-bq - root, -bq + root}) {
      if (wa + t * da >= cylinder_end) consider(t, (q + t * d) / r);
    }
  }
  // Base disc: the plane of axial coordinate 0, within the radius.
  if (std::abs(da) > 1e-18) {
    const double t = -wa / da;
    const cv::Vec3d p_perp = w_perp + t * d_perp;
    if (p_perp.dot(p_perp) <= r * r) consider(t, -a);
  }
  return best;
}

}  // namespace drogue
