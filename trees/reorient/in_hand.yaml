pegbt: 1
name: in_hand
doc: Paper 001's reorientation (sec. II, III.B) with the peg grasped where it stands on the table, turn it in the hand towards the key slot, release it, grasp it again; repeated until the axial error is within range or the bound is reached.
cell: ../../sim/cells/keyhole_hand.yaml
params:
  max_axial_error: "15 deg"   # what the stages' rubbing and key turn take up
  turn: "70 deg"              # one in-hand rotation's range on this hand
root:
  fallback:
    - condition: AxialErrorBelow
      with: {max_axial_error: "${max_axial_error}"}
    - sequence:
        - skill: InHandReorient
          with: {max_angle: "${turn}"}
          timeout: "3 s"
        - skill: Release
          timeout: "1 s"
        - skill: PreShape
          timeout: "1 s"
        - skill: BlindGrasp
          timeout: "1 s"
        - skill: Fail
          with: {reason: "reoriented: look at the axial error again"}
      name: reorientation
  retry: 4                      # looks at the axial error: at most three reorientations
  name: in_hand
