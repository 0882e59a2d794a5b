pegbt: 1
name: generalise
doc: 000's insertion from a three-point contact (sec. 3.2), down to the required depth.
params:
  demos: round_hole_tilted
  depth: "39 mm"
  force_compliance: 2.0e-4
  torque_compliance: 0.1
  stopping_gain: 0.1
  phase_stopping: phase
  mu: 0.7
root:
  sequence:
    - skill: GeneraliseInsertion
      with:
        demos: "${demos}"
        depth: "${depth}"
        force_compliance: "${force_compliance}"
        torque_compliance: "${torque_compliance}"
        stopping_gain: "${stopping_gain}"
        phase_stopping: "${phase_stopping}"
        mu: "${mu}"
      timeout: "12 s"
    - condition: Inserted
      with: {depth: "${depth}"}
