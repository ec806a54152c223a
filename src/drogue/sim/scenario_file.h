// Scenario files (LoadScenarioFile): OpenCV FileStorage YAML; every key but one of `poses` /
// `sweep` is optional; positions are rim centers in the left frame, mm:
//   name: my-scenario
//   seed: 7
//   calibration: calib.yaml          # canonical calibration, relative to this file
//   model: { rim_diameter_mm: 200, depth_mm: 120, num_bands: 4, texture_seed: 3 }  # any field
//   render: { supersampling: 4, box_margin_px: 4 }
//   sensor: { enabled: 1, blur_sigma_px: 0.5, gain_left: 1, gain_right: 0.97,
//             read_noise_gray: 1.5, shot_noise_gray: 0.04 }
//   lighting: { direction_to_light: [-0.3, -0.5, -1], directional: 0.75, ambient: 0.35 }
//   background: { image: building.jpg, distance_mm: 6000, mm_per_texel: 4,
//                 offset_mm: [0, 0], brightness: 0.8, seed: 1 }
//   probe: { base_mm: [350, 450, 300], tip_mm: [117, 0, 1900],  # the refueling probe in
//            radius_mm: 25, albedo: 0.35 }  # every frame (probe.h); present = enabled,
//                                           # base_mm and tip_mm required (left frame, mm)
//   poses:                          # a list of frames ...
//     - { position_mm: [0, 0, 2000], yaw_deg: 0, pitch_deg: 0, roll_deg: 0, visible: 1 }
//   sweep:                          # ... or a linear sweep
//     { start_mm: [-200, 0, 2000], end_mm: [200, 0, 2000], steps: 11,
//       yaw_deg: 0, pitch_deg: 0, roll_deg: 0 }
// Appearance keys (issue 12; every one off at its default, meanings and ranges in the
// Options' headers: drogue_model.h, renderer.h, sensor.h, scenario.h):
//   model: { panel_pattern_seed: 5, coupling_specular: 0.8, coupling_roughness: 0.05,
//            coupling_bevel_deg: 30, canopy_specular: 0.1, canopy_roughness: 0.25,
//            bore_depth_mm: 40, bore_albedo: 0.5 }
//   lighting: { sun_angular_diameter_deg: 0.53, sun_gray: 5000, sun_halo_gray: 60,
//               sun_halo_deg: 5 }
//   background: { type: sky, horizon_gray: 225, zenith_gray: 160, cloud_cover: 0.4,
//                 cloud_gray: 245, cloud_cell_deg: 4, tanker_height_mm: 3000,
//                 tanker_near_mm: 8000, tanker_far_mm: 40000, tanker_half_width_mm: 2500,
//                 tanker_albedo: 0.35 }          # type: photo (default) or sky
//   sensor: { exposure_ms: 5, exposure_subframes: 7, focus_distance_mm: 2500,
//             aperture_mm: 5, vignetting: 0.3, jpeg_quality: 40 }
//   poses: - { position_mm: [...], velocity_mm_s: [800, 0, 0],     # motion at mid-exposure
//              angular_velocity_deg_s: [0, 0, 30] }                # (also keys of sweep)
// With exposure_ms the image integrates the exposure and the ground truth is the pose at
// mid-exposure (the pose given).
// A visible pose whose drogue leaves an image is skipped (sim/scenario.h); a file whose every
// pose is skipped is refused.
// Limits (beyond the Options' own Check()): every number in [-1e9, 1e9]; integers decimal
// and within an int (calibration_io.h, OpenFileStorage); seeds 0..2147483647; sweep.steps
// and the number of poses 1..100000; model.num_bands 1..1000, model.num_struts 0..1000;
// sensor.blur_sigma_px 0..100; sensor.exposure_subframes 3..15 (odd); sensor.jpeg_quality 0..100.
#pragma once

#include <string>

#include "drogue/sim/scenario.h"

namespace drogue {

// Reads a scenario file (format above). Throws InputError naming the file and the key.
Scenario LoadScenarioFile(const std::string& path);

}  // namespace drogue
