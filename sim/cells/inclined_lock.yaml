pegcell: 1
name: inclined_lock
doc: Key-shaped peg into a lock base inclined up to 35 deg about any horizontal axis (paper 004).
fixture:
  kind: inclined_lock
  hole: {shape: round, size: "16.5 mm", depth: "26 mm", key_width: "4.5 mm", key_depth: "3.5 mm"}
  size: ["60 mm", "60 mm"]
  ring_boxes: 32
  position: ["450 mm", "0 mm", "150 mm"]
  mount: compliant
  mount_stiffness: "5e4 N/m"
  mount_rot_stiffness: "100 N m/rad"
  mount_damping: "200 N s/m"
  mount_rot_damping: "1 N m s/rad"
  mass: "0.4 kg"
peg:
  size: "16 mm"
  length: "55 mm"
  chamfer: "0.5 mm"
  key_width: "4 mm"
  key_length: "26 mm"
  key_height: "3 mm"
  mass: "50 g"
  grasp: "45 mm"
random:
  peg_offset: ["0 mm", "2 mm"]
  peg_height: ["3 mm", "8 mm"]
  peg_tilt: ["0 deg", "10 deg"]
  hole_tilt: ["0 deg", "35 deg"]
  hole_tilt_direction: ["0 deg", "360 deg"]
  friction: [0.25, 0.35]
success:
  depth: "22 mm"
  angle: "3 deg"
