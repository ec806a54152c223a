%YAML:1.0
---
# A horizontal sweep like one group of the paper's experiment (section 3.3): the drogue
# faces the rig, rim plane 2000 mm ahead, moved from X = -200 to +200 mm in 11 steps.
# Positions are rim centers in the left camera frame, mm (the rig axis is at X ~ 117 mm,
# midway between the cameras). Format: src/drogue/sim/scenario_file.h.
name: sweep-horizontal
seed: 1
sensor: { blur_sigma_px: 0.5, read_noise_gray: 1.5, shot_noise_gray: 0.04 }
background: { image: building.jpg, distance_mm: 6000, mm_per_texel: 4, offset_mm: [-1500, -1200] }
sweep:
  start_mm: [-83, 0, 2000]
  end_mm: [317, 0, 2000]
  steps: 11
