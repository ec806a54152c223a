// The ray-cast stereo renderer of the simulator and the ground truth of what it renders.
//
// Per camera and pixel, the ray is the inverse of the lens model (UndistortPixel, the
// iteration of cv::undistortPoints run to convergence; cached per camera), so the images
// agree with cv::projectPoints, which gives the ground truth, to ~1e-9 px. The ray is intersected analytically, in double precision, with
// the drogue (drogue_model.h), the optional refueling probe (probe.h) and the background
// plane; the nearest hit gives the radiance: Lambertian shading of the drogue's or the
// probe's albedo under a directional light plus ambient (the same for both cameras, so left
// and right agree), or the background photo. Inside the drogue's bounding box (+ margin,
// clipped to the image) each pixel is the mean of supersampling^2 rays on a regular subpixel
// grid (anti-aliasing, also of the probe's edges over the drogue), each through its own
// undistorted subpixel position; where the grid's four corner rays agree within 2 gray
// levels (no edge in the pixel), their mean stands for the grid. Outside that box a pixel is
// one ray (the probe's edges there are not anti-aliased). The drogue may lie partly or
// wholly outside the images.
//
// Background: a plane perpendicular to the left optical axis at distance_mm, textured with
// a photograph mapped in mm (so both cameras see the same plane), mirrored-tiled to cover
// every view. If the photo is absent, a seeded procedural texture replaces it (and the
// Background's message says so).
//
// Appearance options (issue 12), each off at its default:
// - specular reflection (DrogueModel's coupling_/canopy_specular): a Beckmann microfacet
//   lobe, radiance 255 * ks * E * D(h) / (4 n.v) with D(h) = exp(-tan^2(h) / m^2) /
//   (pi m^2 cos^4(h)), h the half vector of the view and the light directions, E the
//   directional intensity and m^2 = roughness^2 + (sun radius / 2)^2 (a sun of angular size
//   widens the lobe: a perfect mirror shows its disc). Glints exceed 255 and clip.
// - the bore behind the hole (DrogueModel::bore_depth_mm): radiance 255 * (hole_albedo *
//   ambient + bore_albedo * directional * max(0, n.l)) on its wall and bottom, the second
//   term only where the light reaches through the hole (IntersectBore).
// - the sky (BackgroundOptions::type = "sky"): at infinity (no disparity), its gray level a
//   function of the ray's elevation above the left camera's x-z plane, from horizon_gray at
//   0 to zenith_gray at 30 deg and above (horizon_gray below 0); clouds from a seeded noise
//   texture over (azimuth, elevation); the sun's disc (Lighting::sun_angular_diameter_deg,
//   sun_gray) and halo around it; optionally the tanker's underside: a horizontal plane above
//   the rig with a procedural panel texture, shaded by the ambient light.
// The renderer also gives the inverse depth (1 / z in the camera, 0 for the sky) of each
// pixel's center ray when asked (RenderOptions::depth_maps; the sensor's defocus uses it).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "drogue/camera/stereo_rig.h"
#include "drogue/dataset/groundtruth.h"
#include "drogue/sim/drogue_model.h"
#include "drogue/sim/probe.h"

namespace drogue {

struct BackgroundOptions {
  // A file name in OpenCvSamplesDir() (e.g. "building.jpg") or a path; "" = procedural.
  std::string image = "building.jpg";
  double distance_mm = 6000;         // plane distance along the left optical axis, mm
  double mm_per_texel = 4;           // size of one photo pixel on the plane, mm
  cv::Vec2d offset_mm = {0, 0};      // plane (x, y) of the photo's upper-left corner, mm
  double brightness = 0.8;           // photo gray level scale, factor
  std::uint64_t seed = 1;            // seed of the procedural texture (and of clouds, tanker)
  // "photo": the plane above; "sky": the sky at infinity (header comment), the plane unused.
  std::string type = "photo";
  double horizon_gray = 225;         // sky gray level at elevation 0, gray levels
  double zenith_gray = 160;          // sky gray level at elevation >= 30 deg, gray levels
  double cloud_cover = 0;            // fraction of the sky under cloud, [0, 1]
  double cloud_gray = 245;           // gray level of a thick cloud, gray levels
  double cloud_cell_deg = 4;         // coarsest cell of the cloud noise, degrees
  // The tanker's underside: the plane y = -tanker_height_mm (above the rig) for z from
  // tanker_near_mm to tanker_far_mm and |x| <= tanker_half_width_mm, left frame. 0 = none.
  double tanker_height_mm = 0;       // mm, >= 0
  double tanker_near_mm = 8000;      // mm
  double tanker_far_mm = 40000;      // mm, > tanker_near_mm
  double tanker_half_width_mm = 2500;  // mm, > 0
  double tanker_albedo = 0.35;       // mean albedo of its painted panels, [0, 1]

  // Throws InputError naming the field: non-positive distance, scale or brightness, a type
  // other than photo or sky, sky options outside the ranges given.
  void Check() const;
};

struct Background {
  BackgroundOptions options;         // what it was made from (the sky's options)
  cv::Mat texture;                   // CV_32FC1, gray levels (already scaled by brightness);
                                     // for the sky: the cloud noise in [0, 1]
  cv::Mat tanker_texture;            // CV_32FC1 in [0, 1]: the tanker's panels (sky only)
  double distance_mm = 6000;
  double mm_per_texel = 4;
  cv::Vec2d offset_mm = {0, 0};
  std::string message;               // which texture was used, or why the fallback
};

// Loads the photo (gray) or makes the procedural texture. Throws InputError only for bad
// options; a missing photo falls back to the procedural texture.
Background MakeBackground(const BackgroundOptions& options);

// The directory of OpenCV's sample images (Debian package opencv-doc).
std::string OpenCvSamplesDir();

// Candidate background photos (file names in OpenCvSamplesDir(); some may be absent).
const std::vector<std::string>& BackgroundImageCandidates();

struct Lighting {
  cv::Vec3d direction_to_light_in_left = {-0.3, -0.5, -1.0};  // towards the light, any length
  double directional = 0.75;         // directional light intensity, factor of albedo
  double ambient = 0.35;             // ambient light intensity, factor of albedo
  // The sun (the directional light) as seen on a sky background, and its angular size in
  // the specular lobe (header comment). 0 = a point light, no disc.
  double sun_angular_diameter_deg = 0;  // degrees, [0, 10] (the real sun: 0.53)
  double sun_gray = 5000;            // radiance of the sun's disc, gray levels (clips)
  double sun_halo_gray = 0;          // halo: added sky radiance at the sun, falling off as
  double sun_halo_deg = 5;           // exp(-angle / sun_halo_deg); gray levels, degrees

  // Throws InputError naming the field: zero direction, negative intensities, sun options
  // outside the ranges given.
  void Check() const;
};

struct RenderOptions {
  int supersampling = 4;             // rays per pixel side inside the drogue's box (1 = off)
  double box_margin_px = 4;          // margin of the supersampled box around the drogue, px
  bool depth_maps = false;           // also give the inverse depth images (StereoFrame)

  // Throws InputError naming the field: supersampling < 1 or > 16, negative margin.
  void Check() const;
};

struct StereoFrame {
  cv::Mat left, right;               // CV_8UC1, rig.image_size (noise-free: rounded radiance)
  cv::Mat left_radiance, right_radiance;  // CV_32FC1 noise-free radiance, gray levels
  // CV_32FC1 inverse depth 1 / z (camera frame, 1/mm; 0: the sky) of each pixel's center
  // ray; only with RenderOptions::depth_maps, else empty.
  cv::Mat left_inverse_depth, right_inverse_depth;
  // The ground truth (frame = 0: the caller numbers it). Present only when the coupling
  // center (the ground-truth point) lies in front of the left camera (z > 1 mm) and projects
  // inside the left image (0 <= u <= w-1, 0 <= v <= h-1); none without a drogue. So a frame
  // whose center is out of view (drogue partly or wholly outside) has none, and any estimate
  // there is a false report. The probe does not change it: an occluded center is still there.
  std::optional<GroundTruthRow> ground_truth;
  cv::Rect2d box_left_px;            // box of the projected outline, raw left image; empty
  cv::Rect2d box_right_px;           // without a drogue; same in the raw right image
  bool inside_images = false;        // the whole outline projects inside both images
  std::string message;               // notes: the background texture used (or its fallback)
};

// Renders the stereo pair of the drogue at `pose` (no drogue if nullopt) and the `probe`
// (if enabled; both cameras see it, placed in the left frame) in front of `background` under
// `lighting`, and computes the ground truth (rule above): center_px = the coupling center
// through ProjectToLeft (cv::projectPoints with K1, D1), center_in_left_mm, axis_in_left.
// Images are noise-free; ApplySensor (sensor.h) makes camera images of the radiance.
// Per-pixel rays are cached for the last rig used (thread-safe).
// Motion blur: with `exposure_poses` (the drogue's poses at the sub-frames of the exposure)
// each pixel of the drogue's boxes (their union over the sub-frames) is the mean over the
// sub-frames (one ray each, at spread subpixel positions); `pose` (the pose at mid-exposure)
// still gives the ground truth and the boxes.
StereoFrame RenderStereo(const RenderOptions& options, const StereoRig& rig,
                         const DrogueModel& model, const std::optional<DroguePose>& pose,
                         const Background& background, const Lighting& lighting = {},
                         const ProbeOptions& probe = {},
                         const std::vector<DroguePose>& exposure_poses = {});

// The normalized coordinates (x, y, with z = 1) of the ray through the raw pixel position
// `pixel_px`: the inverse of cv::projectPoints with K, D (the fixed-point iteration of
// cv::undistortPoints, run until the step is below 1e-15). Assumes mild distortion, where
// the iteration converges.
cv::Vec2d UndistortPixel(const cv::Matx33d& K, const cv::Vec<double, 5>& D, cv::Point2d pixel_px);

// The boxes of the projected outline (OutlinePointsInLeftMm) in the raw left and right
// images, and whether both lie inside the images with `margin_px` to spare.
struct DrogueBoxes {
  cv::Rect2d left_px, right_px;
  bool inside_images = false;
};
DrogueBoxes ProjectDrogueBoxes(const StereoRig& rig, const DrogueModel& model,
                               const DroguePose& pose, double margin_px = 2);

}  // namespace drogue
