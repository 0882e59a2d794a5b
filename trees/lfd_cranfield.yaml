pegbt: 1
name: lfd_cranfield
doc: >-
  Learning from a demonstration on a Cranfield plate (003): replay the demonstrated insertion as
  DMPs at the perceived part pose, with force/torque feedback and phase stopping; on a persistent
  wrench error (the phase stopped, the peg on the plate beside the hole), the exception
  strategies of 003 (verification, then a search), then the replay resumes, shifted by the
  offset they found (003 sec. 4).
cell: ../sim/cells/cranfield.yaml
params:
  demo: cranfield_round_demo.npz       # a path, or a file in skills/models (square: cranfield_square_demo.npz)
  force_compliance: [2.0e-4, 2.0e-4, 2.0e-4]   # K_s1 (003 eq. 8), m/N
  torque_compliance: [0.02, 0.02, 0.02]        # K_s2 (003 eq. 9), rad/(N m)
  stopping_gain: 0.5                   # alpha_e (003 eq. 15), 1/N; 0: no phase stopping
  phase_stopping: phase                # eq. 15 slows the phase alone; time: pegbt's whole-DMP time scaling
  ilc: false
  max_error: "8 N"                     # the combined error (eq. 16) that stops replay for the exceptions
  force_limit: "50 N"
  push: "10 N"
  # the file under exceptions/: stochastic_points (pegbt's random points in 003's circle), or
  # stochastic_search (003 eq. 18's random walk: 80/84 % against 96/100 % under 003's protocol,
  # docs/papers/003-like-for-like.md), or spiral_search
  search: stochastic_points
  sweep: "4 mm"
  depth: "26 mm"                       # along the perceived axis: 1 mm past the 25 mm success depth
root:
  fallback:
    - sequence:
        - skill: PlayDemonstration
          name: replay
          with:
            demo: "${demo}"
            force_compliance: "${force_compliance}"
            torque_compliance: "${torque_compliance}"
            stopping_gain: "${stopping_gain}"
            phase_stopping: "${phase_stopping}"
            ilc: "${ilc}"
            max_error: "${max_error}"
          timeout: "30 s"
        - condition: Inserted
          with: {depth: "${depth}"}
      name: demonstrated
    - sequence:
        - fallback:
            - include: exceptions/verification.yaml
              with: {push_force: "${push}", d_x: "${sweep}", d_y: "${sweep}"}
            - include: "exceptions/${search}.yaml"
              with: {push_force: "${push}"}
          name: exception_strategies
        - skill: PlayDemonstration       # 003 sec. 4: the replay goes on, shifted by the offset found
          name: resume
          with:
            demo: "${demo}"
            force_compliance: "${force_compliance}"
            torque_compliance: "${torque_compliance}"
            stopping_gain: "${stopping_gain}"
            phase_stopping: "${phase_stopping}"
            ilc: "${ilc}"
            max_error: "${max_error}"
            resume: true
          timeout: "30 s"
        - condition: Inserted
          with: {depth: "${depth}"}
      name: recover
  guard:
    condition: ForceBelow
    with: {max_force: "${force_limit}"}
  name: lfd
