pegcell: 1
name: keyhole_hand
doc: Paper 001's keyhole with its four-finger hand; the peg stands on the table with an axial error of 0-180 deg and is grasped, reoriented in the hand and inserted.
fixture:
  kind: keyhole
  hole: {shape: round, size: "20.5 mm", depth: "30 mm", key_width: "6.5 mm", key_depth: "4.5 mm"}
  size: ["70 mm", "70 mm"]
  ring_boxes: 32
  position: ["500 mm", "0 mm", "100 mm"]
  mount: compliant
  mount_stiffness: "3e4 N/m"
  mount_rot_stiffness: "60 N m/rad"
  mount_damping: "150 N s/m"
  mount_rot_damping: "0.8 N m s/rad"
  mass: "0.3 kg"
peg:
  size: "20 mm"
  length: "60 mm"
  chamfer: "0.5 mm"
  key_width: "6 mm"
  key_length: "30 mm"
  key_height: "4 mm"
  mass: "60 g"
  grasp: "72.5 mm"        # tip to the hand's flange: the palm (12 mm) 0.5 mm above the peg's top, so a push bears on it
embodiment:
  wrist_range: "30 deg"   # 001 sec. II: the wrist alone cannot take back 0-180 deg
hand:
  kind: four_finger
  peg_stand: ["350 mm", "0 mm", "100 mm"]
sensors:
  perception:
    follows_mount: true   # the hole is in the other arm's hand: its kinematics report where it moved
random:
  peg_axial: ["0 deg", "180 deg"]
  hole_yaw: ["-30 deg", "30 deg"]
  friction: [0.3, 0.45]
time_limit: 90
success:
  depth: "25 mm"
  angle: "3 deg"
