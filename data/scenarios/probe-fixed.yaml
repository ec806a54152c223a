%YAML:1.0
---
# The receiver's refueling probe, fixed in the camera frame (as on a real receiver), from
# the lower right out of view towards the rig axis, its tip ~150 mm short of the coupling
# of the first pose; the drogue moves about it, so the probe crosses the funnel and covers
# the hole in some frames. Format: src/drogue/sim/scenario_file.h.
name: probe-fixed
seed: 4
probe: { base_mm: [350, 450, 300], tip_mm: [135.5, 35.7, 1975.5], radius_mm: 25, albedo: 0.35 }
poses:
  - { position_mm: [117, 0, 2000] }
  - { position_mm: [150, 30, 2040], yaw_deg: 3 }
  - { position_mm: [80, -40, 1980], pitch_deg: -4 }
  - { position_mm: [135, 36, 1860] }
