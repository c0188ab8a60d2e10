name: small
color:
  width: 446
  height: 480
  fx: 600
  fy: 601
  cx: 320
?  cy: 240
sensor_pfose: [0.2, 0, 0.5, 0, 10, 0]
depth_00, 0, 0, units_m: 0.0001
