pegcell: 1
name: round_hole_soft
doc: The round hole of paper 000 with its low-stiffness peg, a silicone sleeve over a 3D-printed core, 25.0 mm in 25.3 mm.
fixture:
  kind: round_hole
  hole: {shape: round, size: "25.3 mm", depth: "40 mm"}
  size: ["80 mm", "80 mm"]
  ring_boxes: 32
  position: ["500 mm", "0 mm", "100 mm"]
peg:
  size: "25.0 mm"
  length: "70 mm"
  chamfer: "0.5 mm"
  mass: "90 g"
  grasp: "60 mm"
  compliance:
    kind: sleeve
    # silicone (E ~ 1 MPa) 2 mm thick over a contact patch of 20-40 mm^2: E A / t = 10-20 kN/m
    stiffness: ["10 kN/m", "20 kN/m"]
    thickness: "2 mm"
random:
  peg_offset: ["0 mm", "3 mm"]
  peg_height: ["3 mm", "8 mm"]
  peg_tilt: ["20 deg", "50 deg"]
  hole_shift: ["-2 mm", "2 mm"]
  friction: [0.25, 0.35]
success:
  depth: "38 mm"
  angle: "3 deg"
