base: riseholme.yaml
# LiDAR-only semantics for a robot whose odometry nobody has measured: cfg/riseholme.yaml
# without its robot's over-rotation, the rotation scale's prior centred on exact odometry
# (the quick start's simulated vineyard; docs/localization.md, "Parameters").
motion:
  rotation_scale_prior: 1.0
  rotation_scale_prior_sigma: 0.2
