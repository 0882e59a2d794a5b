pegbt: 1
name: grasp_and_lift
doc: Paper 001's first steps (Fig. 1, Fig. 7(a)-(b)) - the left hand on the holding arm pre-shapes round the part's handle where the part rests on its stand, grasps it blind (eq. 1-6, 13), and under a secure grasp (eq. 15) the holding arm lifts the part to its assembly pose, where eq. 15's medium-gain position control holds it.
cell: ../../sim/cells/keyhole_dual_arm.yaml
params:
  part_lift: "60 mm"           # the cell's fixture.handle.stand_drop: from the stand to the assembly pose
  grasp_force: "40 N"          # the part weighs 0.3 kg, five times the peg
  finger_stiffness: "3000 N/m"
root:
  sequence:
    - skill: PreShape
      with: {hand: left}
      timeout: "1 s"
    - skill: BlindGrasp
      with: {hand: left, grasp_force: "${grasp_force}"}
      timeout: "1 s"
    - parallel:
        - skill: SecureGrasp
          with: {hand: left, grasp_force: "${grasp_force}", finger_stiffness: "${finger_stiffness}"}
        - skill: LiftPart
          with: {offset: ["0 mm", "0 mm", "${part_lift}"], max_speed: "60 mm/s"}
          timeout: "3 s"
      policy: one
      name: lift
  name: grasp_and_lift
