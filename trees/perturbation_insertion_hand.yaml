pegbt: 1
name: perturbation_insertion_hand
doc: Paper 001's procedure on a hand cell - grasp the peg on the table blind, reorient it in the hand (grasp, rotate, release, repeated), hold it securely, lift it over the hole and insert it by the four perturbation stages, switched automatically.
cell: ../sim/cells/keyhole_hand.yaml
params:
  force_limit: "60 N"
  push_force: "10 N"
  rub_range: "15 deg"
  rub_torque: "0.6 N m"  # twice the rigid tree's: its swing also takes up the hand's drift in the axial estimate
  lift: "60 mm"
  grasp_force: "40 N"
  finger_stiffness: "3000 N/m"
  depth: "27 mm"       # along the perceived axis from the grasp frame: the secure grasp yields ~1 mm under the push
root:
  sequence:
    - skill: PreShape
      timeout: "1 s"
    - skill: BlindGrasp
      timeout: "1 s"
    - include: reorient/in_hand.yaml
      with: {max_axial_error: "${rub_range}"}
      remap: {slot_offset: slot_offset}  # the axial error is read against the slot the stages found (none yet: 0)
      name: reorientation
    - parallel:
        - skill: SecureGrasp   # 001 eq. 15 for the whole assembly
          with: {grasp_force: "${grasp_force}", finger_stiffness: "${finger_stiffness}"}
        - sequence:
            - skill: MoveBy
              with: {offset: ["0 mm", "0 mm", "${lift}"]}
              timeout: "3 s"
              name: Lift
            - skill: Tare      # the peg's weight, felt through the fingers, is no contact
            - sequence:  # a jammed attempt backs out over the hole, upright, and tries again
                - skill: ApproachHole
                  with: {height: "8 mm", tolerance: "0.5 mm", max_speed: "150 mm/s"}
                  timeout: "4 s"
                - include: perturbation/stages.yaml
                  with: {push_force: "${push_force}", depth: "${depth}", rub_torque: "${rub_torque}"}
                  remap: {slot_offset: slot_offset}
              retry: 3
              name: assembly
      policy: one
      name: held
  guard:
    condition: ForceBelow
    with: {max_force: "${force_limit}"}
  name: perturbation_insertion_hand
