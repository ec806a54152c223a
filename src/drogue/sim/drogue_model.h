// The parametric drogue of the simulator, its pose, and the analytic ray intersection.
//
// Geometry (defaults from the paper, section 3.1: D = 20 cm, depth Z = 12 cm). Drogue frame:
// origin at the center of the rim plane, +z_d along the axis pointing into the drogue (away
// from the camera when the drogue faces the rig), x_d / y_d in the rim plane.
// - funnel: inner surface of a truncated cone from the rim circle (diameter rim_diameter_mm,
//   z_d = 0) to the throat circle (diameter throat_diameter_mm, z_d = depth_mm);
// - coupling face: a flat disc at z_d = depth_mm inside the throat circle, with a dark
//   central hole (diameter hole_diameter_mm, rendered as a very low albedo);
// - rim annulus: a flat ring in the rim plane from rim_diameter_mm out to
//   rim_diameter_mm + 2 * rim_annulus_width_mm.
// The ground-truth center point is the coupling center on the axis, (0, 0, depth_mm).
//
// Albedo: num_bands alternating light/dark concentric bands on the funnel (the "black and
// white phase" of the paper, section 3.2), num_struts dark radial struts on the funnel and
// the rim annulus, and a fine texture that is a deterministic function of the 3D surface
// point (seeded value noise of the drogue-frame coordinates), so both cameras see the same
// surface and feature matching has texture to hold on to.
#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

namespace drogue {

struct DrogueModel {
  double rim_diameter_mm = 200;       // funnel diameter at the rim plane, mm
  double throat_diameter_mm = 60;     // funnel diameter at the coupling face, mm
  double depth_mm = 120;              // rim plane to coupling face along the axis, mm
  double hole_diameter_mm = 30;       // dark central hole of the coupling face, mm
  double rim_annulus_width_mm = 20;   // radial width of the flat rim ring, mm
  int num_bands = 4;                  // alternating light/dark bands on the funnel, count
  int num_struts = 8;                 // dark radial struts (0 = none), count
  double strut_width_mm = 8;          // width of a strut, mm
  double light_albedo = 0.80;         // albedo of the light bands and the rim annulus, [0,1]
  double dark_albedo = 0.18;          // albedo of the dark bands and the struts, [0,1]
  double face_albedo = 0.55;          // albedo of the coupling face, [0,1]
  double hole_albedo = 0.03;          // albedo of the central hole, [0,1]
  double texture_contrast = 0.35;     // relative amplitude of the fine texture (0 = none)
  double texture_cell_mm = 5;         // cell of the value-noise texture (2 octaves), mm
  std::uint64_t texture_seed = 1;     // seed of the texture
  // Additive texture on the funnel wall, albedo units: the same value noise added as
  // +-wall_texture_albedo to the bands' albedo, so that the dark bands carry as much texture
  // as the light ones (the multiplicative texture above scales with the albedo and leaves
  // the dark bands nearly plain). 0 = none (the default drogue); the `paper-like` scenario's
  // drogue (scenario.h) has it, a funnel matchable across its whole width like the paper's.
  double wall_texture_albedo = 0;

  // Appearance options (issue 12); each is off at its default, leaving the drogue above.
  // Canopy panels: with a non-zero seed the funnel is num_struts panels between the struts
  // (the ribs), each cut along the axis into num_bands stripes; a panel is either one paint
  // or striped, each stripe's paint drawn from white, yellow, red and black
  // (kCanopyPaintAlbedos, their gray levels) by a hash of (seed, panel, stripe). 0 = the
  // concentric bands.
  std::uint64_t panel_pattern_seed = 0;
  // Specular reflection of the light (renderer.h): a Beckmann microfacet lobe of the given
  // rms slope (roughness) on top of the Lambertian albedo; reflectance 0 = matte.
  double coupling_specular = 0;       // metal coupling face (off the hole), [0,1]
  double coupling_roughness = 0.05;   // its rms microfacet slope, (0, 1]
  // The coupling face's shading normal tilts linearly with the radius from -bevel (towards
  // the axis) at the hole's edge to +bevel at the throat: a rounded lip that catches glints
  // from most sun directions (the geometry stays the flat face), degrees, [0, 60].
  double coupling_bevel_deg = 0;
  double canopy_specular = 0;         // glossy paint of the funnel and the rim annulus, [0,1]
  double canopy_roughness = 0.25;     // its rms microfacet slope, (0, 1]
  // A cylindrical bore of the hole's diameter behind the hole, bore_depth_mm deep to a flat
  // bottom, that the light can reach through the hole (IntersectBore). 0 = the flat dark hole.
  double bore_depth_mm = 0;           // mm, [0, 1000]
  double bore_albedo = 0.5;           // albedo of the bore's wall and bottom, [0,1]

  // Throws InputError naming the field: non-positive sizes, throat >= rim, hole > throat,
  // negative counts, albedos outside [0,1], contrast outside [0,1), wall_texture_albedo
  // outside [0, 0.5], the appearance options outside the ranges given (panels need struts).
  void Check() const;

  double RimRadiusMm() const { return rim_diameter_mm / 2; }
  double ThroatRadiusMm() const { return throat_diameter_mm / 2; }
  // Outer radius of the rim annulus: the drogue's outline, mm.
  double OuterRadiusMm() const { return rim_diameter_mm / 2 + rim_annulus_width_mm; }
};

// X_left = rotation_left_from_drogue * X_drogue + rim_center_in_left_mm.
struct DroguePose {
  cv::Matx33d rotation_left_from_drogue = cv::Matx33d::eye();
  cv::Vec3d rim_center_in_left_mm = {0, 0, 2000};
};

// The ground-truth center point: the coupling center (0, 0, depth_mm) in the left frame, mm.
cv::Point3d CouplingCenterInLeftMm(const DrogueModel& model, const DroguePose& pose);

// The unit drogue axis in the left frame, from the rim plane into the drogue (+z_d).
cv::Vec3d AxisInLeft(const DroguePose& pose);

// A pose with the rim center at `rim_center_in_left_mm`; with all angles 0 the drogue faces
// the rig (+z_d along +z of the left camera). rotation = Ry(yaw) * Rx(pitch) * Rz(roll):
// roll about the drogue axis first, then pitch about the camera x axis, then yaw about the
// camera y axis; degrees.
DroguePose FacingPose(cv::Vec3d rim_center_in_left_mm, double yaw_deg = 0, double pitch_deg = 0,
                      double roll_deg = 0);

// Points on the drogue's outline (the outer edge of the rim annulus) and on the throat
// circle, in the left frame, mm: what bounds the drogue's image. `points_per_circle` each.
std::vector<cv::Point3d> OutlinePointsInLeftMm(const DrogueModel& model, const DroguePose& pose,
                                               int points_per_circle = 360);

// The gray albedos of the canopy paints: white, yellow, red, black (their luma).
inline constexpr double kCanopyPaintAlbedos[4] = {0.85, 0.72, 0.30, 0.05};

enum class DrogueSurface { kNone, kRimAnnulus, kFunnel, kCouplingFace };

// The nearest intersection of a ray with the drogue, in the drogue frame.
struct DrogueHit {
  DrogueSurface surface = DrogueSurface::kNone;  // kNone: the ray misses the drogue
  double distance_mm = 0;            // ray parameter of the hit (unit direction), mm
  cv::Vec3d point_in_drogue_mm;      // hit point
  cv::Vec3d normal_in_drogue;        // unit surface normal, turned towards the ray origin
  double albedo = 0;                 // DrogueAlbedo at the hit point, [0,1]
  double specular = 0;               // specular reflectance of the surface, [0,1]
  double roughness = 1;              // its rms microfacet slope
  bool in_hole = false;              // the hit is on the coupling face inside the hole
};

// Intersects the ray origin + t * direction (t > 0, direction a unit vector; both in the
// drogue frame) with the funnel (a thin shell: either side counts), the coupling face and
// the rim annulus, and returns the nearest hit.
DrogueHit IntersectDrogue(const DrogueModel& model, const cv::Vec3d& origin_in_drogue_mm,
                          const cv::Vec3d& direction_in_drogue);

// Where a ray that enters the bore (model.bore_depth_mm > 0) through the hole at
// `entry_in_drogue_mm` (on the coupling face) along `direction_in_drogue` meets its wall or
// bottom, and whether that point sees the light: the line from it towards
// `light_in_drogue` (unit) leaves through the hole (the bore, being convex, shadows only
// by its own opening; the renderer casts no other shadows).
struct BoreHit {
  cv::Vec3d point_in_drogue_mm;
  cv::Vec3d normal_in_drogue;        // unit, into the bore's inside
  bool lit = false;
};
BoreHit IntersectBore(const DrogueModel& model, const cv::Vec3d& entry_in_drogue_mm,
                      const cv::Vec3d& direction_in_drogue, const cv::Vec3d& light_in_drogue);

// Whether the drogue-frame point (on the funnel or the rim annulus) lies on a dark strut.
bool OnStrut(const DrogueModel& model, const cv::Vec3d& point_in_drogue_mm);

// The albedo of `surface` at `point_in_drogue_mm` (bands, struts, hole, texture), [0,1].
double DrogueAlbedo(const DrogueModel& model, DrogueSurface surface,
                    const cv::Vec3d& point_in_drogue_mm);

}  // namespace drogue
