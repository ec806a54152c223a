%YAML:1.0
---
# A few hand-placed frames with attitude, another drogue size, stronger noise and light
# from the right, and one frame without the drogue (a negative for detector training).
# Format: src/drogue/sim/scenario_file.h.
name: poses-tilted
seed: 2
model: { rim_diameter_mm: 220, depth_mm: 130, num_bands: 6, num_struts: 6, texture_seed: 5 }
render: { supersampling: 4 }
sensor: { blur_sigma_px: 0.8, read_noise_gray: 3, shot_noise_gray: 0.08, gain_right: 0.93 }
lighting: { direction_to_light: [0.6, -0.4, -1], directional: 0.7, ambient: 0.3 }
background: { image: fruits.jpg, distance_mm: 5000, mm_per_texel: 3 }
poses:
  - { position_mm: [117, 0, 2000] }
  - { position_mm: [0, 150, 2200], yaw_deg: 10, pitch_deg: -5, roll_deg: 20 }
  - { position_mm: [300, -200, 2600], yaw_deg: -12, pitch_deg: 8 }
  - { position_mm: [117, 0, 2000], visible: 0 }
