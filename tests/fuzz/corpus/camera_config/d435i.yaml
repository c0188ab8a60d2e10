# Intel RealSense D435i as mounted on the Riseholme robot.
# Depth intrinsics are the published ones (848x480). The colour intrinsics are nominal D435i
# values for 1280x720 (the dataset does not publish them): replace them with your unit's
# calibration (`rs-enumerate-devices -c`).
name: d435i
depth:
  width: 848
  height: 480
  fx: 419.92
  fy: 419.92
  cx: 426.27
  cy: 241.27
  dist: [0, 0, 0, 0, 0]      # k1 k2 p1 p2 k3
color:
  width: 1280
  height: 720
  fx: 910.0
  fy: 910.0
  cx: 640.0
  cy: 360.0
  dist: [0, 0, 0, 0, 0]
# Colour camera in the depth camera frame: x, y, z [m], yaw, pitch, roll [deg].
color_from_depth: [0, 0, 0, 0, 0, 0]
# Depth camera on the robot (MRPT convention: looking along +X): x, y, z [m], yaw, pitch, roll [deg].
sensor_pose: [0, 0, 0, 0, 0, 0]
depth_units_m: 0.001
max_depth_m: 10.0
