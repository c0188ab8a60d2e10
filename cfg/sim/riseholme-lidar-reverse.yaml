# The reverse twin of riseholme-lidar.yaml: the same world, sensors and errors, the route
# driven from its end (backwards in time, facing the direction of motion).
base: riseholme-lidar.yaml
name: riseholme-lidar-reverse
trajectory:
  direction: reverse
