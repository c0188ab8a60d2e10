sensor_pose: [1e300, 0, 0, 0, 0, .nan]
max_depth_m: .inf
