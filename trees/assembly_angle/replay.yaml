pegbt: 1
name: replay
doc: >-
  The comparison 000 draws with earlier learning from demonstration: 003's replay of one
  demonstration (the set's first) as Cartesian DMPs from the present pose, with its force
  feedback and phase stopping, then the depth check. The set's other parameters are unused.
params:
  demos: round_hole_tilted
  demo: round_hole_tilted/demo_000.npz
  depth: "39 mm"
  force_compliance: 2.0e-4
  torque_compliance: 0.1
  stopping_gain: 0.1
  phase_stopping: phase
  mu: 0.7
root:
  sequence:
    - skill: PlayDemonstration
      with: {demo: "${demo}", max_error: "1000 N", phase_stopping: "${phase_stopping}"}
      timeout: "12 s"
    - condition: Inserted
      with: {depth: "${depth}"}
