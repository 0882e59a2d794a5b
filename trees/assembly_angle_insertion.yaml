pegbt: 1
name: assembly_angle_insertion
doc: >-
  000's tilted insertion on the round hole: from the perceived hole, the three-point-contact
  search (sec. 2.1), then the demonstrated lean-and-turn generalised from the closest of a set of
  demonstrations by DMPs and DC-DMPs, tracking the force/torque profile of the weighted RBF
  networks with online correction (sec. 3.2); if it fails, the peg is set upright above the hole
  and the exception strategies (a search, 003) find the hole for a straight push.
cell: ../sim/cells/round_hole.yaml
params:
  demos: round_hole_tilted             # a folder of demonstrations (skills/models, or a path)
  insertion: generalise                # or replay: 003's single-demonstration replay (assembly_angle/replay.yaml)
  depth: "39 mm"                       # along the perceived axis: 1 mm past the 38 mm success depth
  force_compliance: 2.0e-4             # eq. 34 as a compliance, m/N
  torque_compliance: 0.1               # eq. 36 on c, rad/(N m)
  stopping_gain: 0.1                   # alpha_e of eq. 38, 1/N
  phase_stopping: phase                # eq. 38 slows the phase alone; time: pegbt's whole-DMP time scaling
  mu: 0.7                              # eq. 33: task similarity D against accuracy R
  force_limit: "50 N"
  push: "10 N"
root:
  fallback:
    - sequence:
        - skill: ThreePointContact
          timeout: "8 s"
        - include: "assembly_angle/${insertion}.yaml"
          with:
            demos: "${demos}"
            depth: "${depth}"
            force_compliance: "${force_compliance}"
            torque_compliance: "${torque_compliance}"
            stopping_gain: "${stopping_gain}"
            phase_stopping: "${phase_stopping}"
            mu: "${mu}"
      name: tilted
    - sequence:
        - skill: ApproachHole
          with: {height: "5 mm", tolerance: "0.3 mm", angle_tolerance: "0.5 deg"}
          timeout: "4 s"
        - include: exceptions/spiral_search.yaml
          with: {push_force: "${push}"}
        - skill: Insert
          with:
            push_force: "${push}"
            depth: "${depth}"
            stiffness: ["200 N/m", "200 N/m", 0, "2 N m/rad", "2 N m/rad", "2 N m/rad"]
            damping: ["400 N s/m", "400 N s/m", "400 N s/m", "0.1 N m s/rad", "0.1 N m s/rad", "0.1 N m s/rad"]
          timeout: "5 s"
      name: recover
  guard:
    condition: ForceBelow
    with: {max_force: "${force_limit}"}
  name: assembly
