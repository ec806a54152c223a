%YAML:1.0
---
# Renders not tuned on (README, "The paper's stages against ground truth"): lens distortion,
# another texture seed, another background, other poses. Format: src/drogue/sim/scenario_file.h.
name: unseen
seed: 11
calibration: distorted-calib.yaml
model: { texture_seed: 7 }
background: { image: fruits.jpg, distance_mm: 6000, mm_per_texel: 4, brightness: 0.8 }
poses:
  - { position_mm: [0, 0, 2000] }
  - { position_mm: [150, 0, 1900] }
  - { position_mm: [-180, 60, 2100] }
  - { position_mm: [60, -300, 1950] }
  - { position_mm: [-90, 350, 2050] }
  - { position_mm: [200, 120, 1880] }
  - { position_mm: [-150, -200, 2120] }
  - { position_mm: [100, 250, 2000] }
  - { position_mm: [-60, -380, 1900] }
  - { position_mm: [30, 180, 2150] }
