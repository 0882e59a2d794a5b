pegbt: 1
name: dual_arm_keyhole
doc: Paper 001's whole procedure on its dual-arm cell (Fig. 1) - the hand on one UR5e grasps the peg on the table blind, reorients it by grasp, in-hand rotation and release (repeated), holds it securely and inserts it by the four perturbation stages, switched automatically, into the part the other UR5e holds under 001 eq. 15; the perturbation wrenches push that arm.
cell: ../sim/cells/keyhole_dual_arm.yaml
root:
  include: perturbation_insertion_hand.yaml   # the hand procedure, unchanged: the arms sit behind the same arm capability
  share_blackboard: true                       # one blackboard, as when the hand tree runs on its own
  name: dual_arm_keyhole
