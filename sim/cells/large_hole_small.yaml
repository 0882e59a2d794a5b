pegcell: 1
name: large_hole_small
doc: 18 mm peg into a 20 mm hole, the second peg/hole pair of paper 002.
fixture:
  kind: large_hole
  hole: {shape: round, size: "20 mm", depth: "30 mm"}
  size: ["70 mm", "70 mm"]
  ring_boxes: 32
  position: ["500 mm", "0 mm", "100 mm"]
peg:
  size: "18 mm"
  length: "60 mm"
  chamfer: "0.5 mm"
  mass: "45 g"
  grasp: "50 mm"
random:
  peg_offset: ["0 mm", "3 mm"]
  peg_height: ["3 mm", "8 mm"]
  peg_tilt: ["0 deg", "10 deg"]
  hole_tilt: ["0 deg", "5 deg"]
  hole_tilt_direction: ["0 deg", "360 deg"]
  friction: [0.25, 0.35]
success:
  depth: "28 mm"
  angle: "3 deg"
sensors:
  perception:
    kind: camera  # the hole pose is what LocateHole finds in the camera's frame (002 sec. 2)
  cameras:
    # an RGB-D camera on a stand in front of the plate, 20 deg off vertical (002: a RealSense D455)
    - name: overhead
      position: ["500 mm", "-120 mm", "420 mm"]
      target: ["500 mm", "0 mm", "100 mm"]
      resolution: [320, 240]
      fovy: "30 deg"
      depth_range: ["100 mm", "1000 mm"]
      depth_noise: "0.3 mm"
      rgb_noise: 2
