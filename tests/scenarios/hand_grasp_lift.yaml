pegbt: 1
name: hand_grasp_lift
doc: Grasp the standing peg blind, turn it 30 deg in the hand on the table, then hold it securely through a 5 cm lift (001 sec. III).
cell: ../../sim/cells/keyhole_hand.yaml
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
        - sequence:
            - skill: MoveBy
              with: {offset: ["0 mm", "0 mm", "50 mm"]}
              timeout: "3 s"
            - skill: Wait
              with: {duration: "0.5 s"}
      policy: one
      name: lift
