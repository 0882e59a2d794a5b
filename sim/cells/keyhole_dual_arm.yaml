pegcell: 1
name: keyhole_dual_arm
doc: Paper 001's whole cell (Fig. 1) - one UR5e's four-finger hand (the left) grasps the keyhole part by its handle on its stand, lifts it and holds it under medium-gain position control (001 eq. 15); the other UR5e's hand (the right) grasps the peg standing on the table with an axial error of 0-180 deg, reorients it in the hand and inserts it.
fixture:
  kind: keyhole
  hole: {shape: round, size: "20.5 mm", depth: "30 mm", key_width: "6.5 mm", key_depth: "4.5 mm"}
  size: ["100 mm", "100 mm"]  # wider than the left hand's palm (84 mm): the stand's rails lie outside it
  ring_boxes: 32
  position: ["500 mm", "0 mm", "100 mm"]   # the assembly pose, where the left hand lifts the part to
  mass: "0.3 kg"          # carried by the left hand: the part is free
  handle: {size: "20 mm", length: "45 mm", stand_drop: "60 mm"}  # the peg's diameter: the hand is sized for it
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
  holder_grip: hand       # 001's left hand on the holder grasps the part's handle on its stand and lifts it
  inertia_shaping: false  # the arm's own inertia: the tree inserts dev 0-99 94/100 so, 79/100 with the shaping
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
