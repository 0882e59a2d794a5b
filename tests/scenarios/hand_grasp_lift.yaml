pegbt: 1
name: hand_grasp_lift
doc: Grasp the standing peg blind, turn it 30 deg in the hand on the table, then hold it securely through a 5 cm lift (001 sec. III) and for `hold` after it.
cell: ../../sim/cells/keyhole_hand.yaml
params:
  hold: "0.5 s"
  grasp_force: "30 N"          # SecureGrasp's defaults
  finger_stiffness: "800 N/m"
root:
  sequence:
    - skill: PreShape
      timeout: "1 s"
    - skill: BlindGrasp
      timeout: "1 s"
    - skill: InHandRotate
      with: {angle: "30 deg"}
      timeout: "3 s"
    - parallel:
        - skill: SecureGrasp
          with: {grasp_force: "${grasp_force}", finger_stiffness: "${finger_stiffness}"}
        - sequence:
            - skill: MoveBy
              with: {offset: ["0 mm", "0 mm", "50 mm"]}
              timeout: "3 s"
            - skill: Wait
              with: {duration: "${hold}"}
      policy: one
      name: lift
