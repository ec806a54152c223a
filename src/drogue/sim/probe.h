// The receiver's refueling probe: the occluder of the docking scenarios.
//
// Geometry, in the left camera frame: a solid cylinder of radius_mm around the segment from
// base_in_left_mm towards tip_in_left_mm, closed by a flat disc at the base and by a
// hemisphere (the nozzle) whose apex is the tip point: the cylinder ends, and the
// hemisphere's center lies, radius_mm short of the tip. The probe is a plain painted metal
// of uniform albedo, shaded by the renderer with the drogue's Lambertian light model.
#pragma once

#include <opencv2/core.hpp>

namespace drogue {

struct ProbeOptions {
  bool enabled = false;              // false: no probe in the scene
  cv::Vec3d base_in_left_mm = {350, 450, 300};   // center of the base disc (lower right, out of view), mm
  cv::Vec3d tip_in_left_mm = {117, 0, 1500};     // apex of the hemispherical tip, mm
  double radius_mm = 25;             // radius of the cylinder and of the tip, mm
  double albedo = 0.35;              // uniform albedo, [0,1]

  // Throws InputError naming the field: non-finite points, radius <= 0, base-to-tip length
  // <= radius_mm, albedo outside [0,1]. Accepts anything when disabled.
  void Check() const;
};

struct ProbeHit {
  bool hit = false;                  // false: the ray misses the probe
  double distance_mm = 0;            // ray parameter of the hit (unit direction), mm
  cv::Vec3d normal_in_left;          // unit outward surface normal at the hit
};

// The nearest intersection (t > 0) of the ray origin + t * direction (unit direction, left
// frame) with the probe's surface (base disc, cylinder, hemispherical tip). Exact (closed
// form). Assumes the probe is enabled and valid (Check).
ProbeHit IntersectProbe(const ProbeOptions& probe, const cv::Vec3d& origin_in_left_mm,
                        const cv::Vec3d& direction_in_left);

}  // namespace drogue
