%YAML:1.0
---
# Renders not tuned on, made for the check of issue 11 and not looked at before it (README,
# "The paper's stages against ground truth"). Format: src/drogue/sim/scenario_file.h.
name: fresh-b
seed: 29
calibration: distorted-calib.yaml
model: { texture_seed: 31, wall_texture_albedo: 0.08 }
background: { image: baboon.jpg, distance_mm: 5000, mm_per_texel: 3, brightness: 0.7 }
poses:
  - { position_mm: [20, -10, 1980] }
  - { position_mm: [-160, 40, 1920] }
  - { position_mm: [190, -80, 2080] }
  - { position_mm: [-40, 320, 1960] }
  - { position_mm: [110, -260, 2140] }
  - { position_mm: [-200, -150, 1870] }
  - { position_mm: [80, 200, 2030] }
  - { position_mm: [-120, 380, 2100] }
  - { position_mm: [160, 60, 1900] }
  - { position_mm: [-10, -350, 2010] }
