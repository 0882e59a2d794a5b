pegcell: 1
name: cranfield
doc: Cranfield-style base plate with round and square holes, its pose known only through 3D vision (paper 003).
time_limit: "60 s"  # above the cranfield tree's own bound (52 s: approach, nominal, verification, 25 s search)
fixture:
  kind: cranfield
  hole: {shape: round, size: "20.3 mm", depth: "30 mm", x: "-40 mm", y: "25 mm"}
  other_holes:
    - {shape: round, size: "20.3 mm", depth: "30 mm", x: "40 mm", y: "25 mm"}
    - {shape: square, size: "20.3 mm", depth: "30 mm", x: "-40 mm", y: "-30 mm"}
    - {shape: square, size: "20.3 mm", depth: "30 mm", x: "40 mm", y: "-30 mm"}
  size: ["200 mm", "150 mm"]
  ring_boxes: 32
  position: ["500 mm", "0 mm", "60 mm"]
peg:
  size: "20 mm"
  length: "60 mm"
  chamfer: "0.5 mm"
  mass: "60 g"
  grasp: "50 mm"
sensors:
  perception:
    error_centre: "1 mm"
    error_edge: "3.5 mm"
    error_max: "5 mm"
    workspace_centre: ["500 mm", "0 mm"]
    workspace_half: ["250 mm", "100 mm"]
random:
  start_from: perceived
  peg_height: ["10 mm", "20 mm"]
  hole_shift: ["-80 mm", "80 mm"]
  hole_yaw: ["-20 deg", "20 deg"]
  friction: [0.25, 0.35]
success:
  depth: "25 mm"
  angle: "3 deg"
