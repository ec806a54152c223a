%YAML:1.0
---
# The default drogue with a 40 mm bore that the sun lights from the upper left, seen off
# axis at 2.2-2.5 m: a strip of the lit wall shows inside the rim on the far side, the
# stereo-model's main remaining bias (README, "Real-world appearance in the simulator").
# Format: src/drogue/sim/scenario_file.h. Run with `drogue track DIR --box-from-groundtruth`.
name: lit-bore-wall
seed: 3
model: { bore_depth_mm: 40, bore_albedo: 0.5 }
lighting: { direction_to_light: [-0.4, -0.6, -1] }
sensor: { enabled: 1, read_noise_gray: 1.0, shot_noise_gray: 0.0, blur_sigma_px: 1.2 }
poses:
  - { position_mm: [0.0, 0.0, 2500.0] }
  - { position_mm: [100.0, -30.0, 2500.0] }
  - { position_mm: [100.0, 0.0, 2500.0] }
  - { position_mm: [100.0, 60.0, 2500.0] }
  - { position_mm: [150.0, -30.0, 2500.0] }
  - { position_mm: [150.0, 0.0, 2500.0] }
  - { position_mm: [150.0, 60.0, 2500.0] }
  - { position_mm: [-150.0, 60.0, 2500.0] }
  - { position_mm: [-150.0, -100.0, 2500.0] }
  - { position_mm: [60.0, 120.0, 2200.0] }
