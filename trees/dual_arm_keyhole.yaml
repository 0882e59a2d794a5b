pegbt: 1
name: dual_arm_keyhole
doc: Paper 001's whole procedure on its dual-arm cell (Fig. 1) - the left hand on the holding UR5e grasps the part with the hole on its stand and lifts it to the assembly pose, where eq. 15 holds it through the hand's grasp; the right hand on the other UR5e grasps the peg on the table blind, reorients it by grasp, in-hand rotation and release (repeated), holds it securely and inserts it by the four perturbation stages, switched automatically; the perturbation wrenches push the holding arm.
cell: ../sim/cells/keyhole_dual_arm.yaml
params:
  grasp_force: "40 N"          # the left hand's secure grasp on the part's handle
  finger_stiffness: "3000 N/m"
root:
  sequence:
    - include: hold/grasp_and_lift.yaml
      with: {grasp_force: "${grasp_force}", finger_stiffness: "${finger_stiffness}"}
      name: grasp_and_lift
    - parallel:
        - skill: SecureGrasp   # the left hand keeps the part through the whole assembly (001 eq. 15)
          with: {hand: left, grasp_force: "${grasp_force}", finger_stiffness: "${finger_stiffness}"}
          name: HoldPart
        - include: perturbation_insertion_hand.yaml   # the hand procedure, unchanged: the arms sit behind the same arm capability
          share_blackboard: true                       # one blackboard, as when the hand tree runs on its own
          name: insertion
      policy: one
      name: held_part
  name: dual_arm_keyhole
