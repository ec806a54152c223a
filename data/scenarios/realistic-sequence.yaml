%YAML:1.0
---
# A smooth approach in the real-world appearance (issue 12's stage-1 check: after the first
# acquisition the detector should run on few frames). Format: src/drogue/sim/scenario_file.h.
# 40 frames at 30 frames/s, 3.4 m to 1.9 m with a lateral sway; velocities for the motion blur.
name: realistic-sequence
seed: 41
model: { panel_pattern_seed: 5, coupling_specular: 0.8, coupling_roughness: 0.05, canopy_specular: 0.1,
         canopy_roughness: 0.25, bore_depth_mm: 40, bore_albedo: 0.5 }
lighting: { direction_to_light: [-0.4, -0.6, -1], sun_angular_diameter_deg: 0.53, sun_gray: 5000,
            sun_halo_gray: 60, sun_halo_deg: 5 }
background: { type: sky, horizon_gray: 215, zenith_gray: 150, cloud_cover: 0.4, cloud_gray: 240,
              cloud_cell_deg: 4, tanker_height_mm: 3000, tanker_near_mm: 8000, tanker_far_mm: 40000,
              tanker_half_width_mm: 2500, tanker_albedo: 0.35 }
sensor: { enabled: 1, read_noise_gray: 1.5, shot_noise_gray: 0.04, gain_left: 1, gain_right: 0.85,
          exposure_ms: 4, exposure_subframes: 5, vignetting: 0.3, jpeg_quality: 60 }
poses:
  - { position_mm: [0.0, -80.0, 3400.0], yaw_deg: 0.00, pitch_deg: 0.00, velocity_mm_s: [725, 419, -1154] }
  - { position_mm: [24.1, -66.2, 3361.5], yaw_deg: 0.74, pitch_deg: 0.76, velocity_mm_s: [716, 408, -1154] }
  - { position_mm: [47.5, -53.1, 3323.1], yaw_deg: 1.46, pitch_deg: 1.49, velocity_mm_s: [688, 374, -1154] }
  - { position_mm: [69.7, -41.4, 3284.6], yaw_deg: 2.17, pitch_deg: 2.16, velocity_mm_s: [642, 321, -1154] }
  - { position_mm: [90.1, -31.9, 3246.2], yaw_deg: 2.84, pitch_deg: 2.76, velocity_mm_s: [580, 250, -1154] }
  - { position_mm: [108.2, -24.9, 3207.7], yaw_deg: 3.47, pitch_deg: 3.26, velocity_mm_s: [502, 166, -1154] }
  - { position_mm: [123.4, -20.9, 3169.2], yaw_deg: 4.04, pitch_deg: 3.64, velocity_mm_s: [412, 73, -1154] }
  - { position_mm: [135.5, -20.1, 3130.8], yaw_deg: 4.56, pitch_deg: 3.89, velocity_mm_s: [311, -24, -1154] }
  - { position_mm: [144.1, -22.5, 3092.3], yaw_deg: 5.00, pitch_deg: 4.00, velocity_mm_s: [202, -120, -1154] }
  - { position_mm: [148.9, -28.0, 3053.8], yaw_deg: 5.37, pitch_deg: 3.96, velocity_mm_s: [87, -209, -1154] }
  - { position_mm: [149.9, -36.4, 3015.4], yaw_deg: 5.66, pitch_deg: 3.78, velocity_mm_s: [-29, -287, -1154] }
  - { position_mm: [147.0, -47.0, 2976.9], yaw_deg: 5.86, pitch_deg: 3.46, velocity_mm_s: [-145, -350, -1154] }
  - { position_mm: [140.3, -59.5, 2938.5], yaw_deg: 5.97, pitch_deg: 3.02, velocity_mm_s: [-257, -394, -1154] }
  - { position_mm: [129.9, -73.0, 2900.0], yaw_deg: 6.00, pitch_deg: 2.47, velocity_mm_s: [-362, -416, -1154] }
  - { position_mm: [116.2, -87.0, 2861.5], yaw_deg: 5.93, pitch_deg: 1.83, velocity_mm_s: [-459, -416, -1154] }
  - { position_mm: [99.5, -100.5, 2823.1], yaw_deg: 5.77, pitch_deg: 1.13, velocity_mm_s: [-543, -394, -1154] }
  - { position_mm: [80.2, -113.0, 2784.6], yaw_deg: 5.53, pitch_deg: 0.38, velocity_mm_s: [-613, -350, -1154] }
  - { position_mm: [58.8, -123.6, 2746.2], yaw_deg: 5.20, pitch_deg: -0.38, velocity_mm_s: [-667, -287, -1154] }
  - { position_mm: [35.9, -132.0, 2707.7], yaw_deg: 4.79, pitch_deg: -1.13, velocity_mm_s: [-704, -209, -1154] }
  - { position_mm: [12.1, -137.5, 2669.2], yaw_deg: 4.31, pitch_deg: -1.83, velocity_mm_s: [-723, -120, -1154] }
  - { position_mm: [-12.1, -139.9, 2630.8], yaw_deg: 3.76, pitch_deg: -2.47, velocity_mm_s: [-723, -24, -1154] }
  - { position_mm: [-35.9, -139.1, 2592.3], yaw_deg: 3.16, pitch_deg: -3.02, velocity_mm_s: [-704, 73, -1154] }
  - { position_mm: [-58.8, -135.1, 2553.8], yaw_deg: 2.51, pitch_deg: -3.46, velocity_mm_s: [-667, 166, -1154] }
  - { position_mm: [-80.2, -128.1, 2515.4], yaw_deg: 1.82, pitch_deg: -3.78, velocity_mm_s: [-613, 250, -1154] }
  - { position_mm: [-99.5, -118.6, 2476.9], yaw_deg: 1.10, pitch_deg: -3.96, velocity_mm_s: [-543, 321, -1154] }
  - { position_mm: [-116.2, -106.9, 2438.5], yaw_deg: 0.37, pitch_deg: -4.00, velocity_mm_s: [-459, 374, -1154] }
  - { position_mm: [-129.9, -93.8, 2400.0], yaw_deg: -0.37, pitch_deg: -3.89, velocity_mm_s: [-362, 408, -1154] }
  - { position_mm: [-140.3, -80.0, 2361.5], yaw_deg: -1.10, pitch_deg: -3.64, velocity_mm_s: [-257, 419, -1154] }
  - { position_mm: [-147.0, -66.2, 2323.1], yaw_deg: -1.82, pitch_deg: -3.26, velocity_mm_s: [-145, 408, -1154] }
  - { position_mm: [-149.9, -53.1, 2284.6], yaw_deg: -2.51, pitch_deg: -2.76, velocity_mm_s: [-29, 374, -1154] }
  - { position_mm: [-148.9, -41.4, 2246.2], yaw_deg: -3.16, pitch_deg: -2.16, velocity_mm_s: [87, 321, -1154] }
  - { position_mm: [-144.1, -31.9, 2207.7], yaw_deg: -3.76, pitch_deg: -1.49, velocity_mm_s: [202, 250, -1154] }
  - { position_mm: [-135.5, -24.9, 2169.2], yaw_deg: -4.31, pitch_deg: -0.76, velocity_mm_s: [311, 166, -1154] }
  - { position_mm: [-123.4, -20.9, 2130.8], yaw_deg: -4.79, pitch_deg: -0.00, velocity_mm_s: [412, 73, -1154] }
  - { position_mm: [-108.2, -20.1, 2092.3], yaw_deg: -5.20, pitch_deg: 0.76, velocity_mm_s: [502, -24, -1154] }
  - { position_mm: [-90.1, -22.5, 2053.8], yaw_deg: -5.53, pitch_deg: 1.49, velocity_mm_s: [580, -120, -1154] }
  - { position_mm: [-69.7, -28.0, 2015.4], yaw_deg: -5.77, pitch_deg: 2.16, velocity_mm_s: [642, -209, -1154] }
  - { position_mm: [-47.5, -36.4, 1976.9], yaw_deg: -5.93, pitch_deg: 2.76, velocity_mm_s: [688, -287, -1154] }
  - { position_mm: [-24.1, -47.0, 1938.5], yaw_deg: -6.00, pitch_deg: 3.26, velocity_mm_s: [716, -350, -1154] }
  - { position_mm: [-0.0, -59.5, 1900.0], yaw_deg: -5.97, pitch_deg: 3.64, velocity_mm_s: [725, -394, -1154] }
