# riseholme-lidar.yaml with the strongest over-rotation measured on this robot's recordings:
# U-turns reported 1.45x what they turned (rh_run1: 1.18x). Checks that the rotation-scale
# prior of cfg/riseholme.yaml learns the whole range (docs/localization.md, "Parameters").
base: riseholme-lidar.yaml
name: riseholme-lidar-overrotation
odometry:
  heading_scale_error: 0.45
