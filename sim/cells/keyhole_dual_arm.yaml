pegcell: 1
name: keyhole_dual_arm
doc: Paper 001's whole cell (Fig. 1) - one UR5e holds the keyhole part under medium-gain position control (001 eq. 15), the other carries the four-finger hand that grasps the peg standing on the table with an axial error of 0-180 deg, reorients it in the hand and inserts it.
fixture:
  kind: keyhole
  hole: {shape: round, size: "20.5 mm", depth: "30 mm", key_width: "6.5 mm", key_depth: "4.5 mm"}
  size: ["70 mm", "70 mm"]
  ring_boxes: 32
  position: ["500 mm", "0 mm", "100 mm"]
  mass: "0.3 kg"          # carried by the holding arm: the part is free, welded to its flange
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
  kind: dual_arm_hands    # the hand on the UR5e at the origin; the holder at holder_base grips the part's +x face
  wrist_range: "30 deg"   # 001 sec. II: the wrist alone cannot take back 0-180 deg
  holder_stiffness: "1000 N/m"  # 001 eq. 15's k_p, the top of the paper's 500-1000 N/m
hand:
  kind: four_finger
  peg_stand: ["350 mm", "0 mm", "100 mm"]
sensors:
  perception:
    follows_mount: true   # the hole is in the other arm's hand: its kinematics report where it moved
physics:
  impratio: 100          # the fingertips' friction held stiff: at 10 a held peg creeps several degrees in the grasp under the insertion's contact moments
random:
  peg_axial: ["0 deg", "180 deg"]
  hole_yaw: ["-30 deg", "30 deg"]
  friction: [0.3, 0.45]
time_limit: 90
success:
  depth: "25 mm"
  angle: "3 deg"
