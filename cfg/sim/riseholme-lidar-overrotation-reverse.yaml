# The reverse twin of riseholme-lidar-overrotation.yaml: the route driven from its end.
base: riseholme-lidar-overrotation.yaml
name: riseholme-lidar-overrotation-reverse
trajectory:
  direction: reverse
