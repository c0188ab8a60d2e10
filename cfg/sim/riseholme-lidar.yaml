# The real Riseholme traverse as a simulation: the surveyed vineyard (the RTK survey is the
# world), the route of rh_run1 driven as recorded (its RTK track: speeds, stops, turns),
# LiDAR-only (no camera), paper 2's gm GPS, and the error statistics of rh_run1 as
# `spf sim stats` measures them (docs/simulator.md has the side-by-side table; every value
# below was chosen on that table, seeds 1-3, and checked on seeds 1-10):
# - odometry that over-rotates every turn (skid-steer: 1.18x) and drifts in heading,
# - a scan plane full of thin clutter (weeds, foliage, unmapped objects beyond the rows),
# - dead vines (in the survey, not in the field), a survey that is not exact (the posts of
#   the Riseholme survey are calculated, not measured), and a LiDAR mounted 0.1 m ahead of
#   the GPS antenna that the recording does not declare (as the real import).
name: riseholme-lidar
layout: ../../maps/riseholme/riseholme_poles_trunk.geojson
frame_rate: 3.4
world:
  weeds_per_m2: 0.5
  foliage_per_m: 12
  foliage_half_width: 0.3
  foliage_radius: [0.003, 0.01]
  headland_objects: 120
  headland_depth: 15
  missing_vines: 0.12
trajectory:
  route: ../../data/riseholme-run1/ground_truth.tum
  direction: forward
camera:
  enabled: false
lidar:
  x: 0.1
  mount_known: false
  range_sigma: 0.02
gps:
  model: gm
odometry:
  scale_error: 0.05                 # rh_run1: 1.05 m of odometry per metre driven in every row (net displacement, 11 rows: 1.052 +- 0.009)
  heading_scale_error: 0.18         # rh_run1: U-turns over-rotated 1.12-1.34x, median 1.19
  turn_noise_deg_per_sqrt_rad: 3.0
  heading_drift_deg_per_m: 0.29       # rh_run1: 0.268 between U-turns, 0.26 over the whole path (69.2 deg in 267 m)
  heading_noise_deg_per_sqrt_m: 0.6   # rh_run1: the stretches' drifts scatter by 0.79 deg/sqrt(m) (simulated 0.88)
survey:
  noise_sigma: 0.06
