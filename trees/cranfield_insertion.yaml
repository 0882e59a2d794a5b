pegbt: 1
name: cranfield_insertion
doc: >-
  Nominal insertion at the perceived hole of a Cranfield plate; on a persistent force/torque
  error, the exception strategies of 003 (verification, then a search), then insertion again.
cell: ../sim/cells/cranfield.yaml
params:
  force_limit: "50 N"
  push: "10 N"
  # the file under exceptions/: stochastic_points (pegbt's random points in 003's circle), or
  # stochastic_search (003 eq. 18's random walk: 80/84 % against 96/100 % under 003's protocol,
  # docs/papers/003-like-for-like.md), or spiral_search
  search: stochastic_points
  sweep: "4 mm"               # d_x = d_y of the verification
  depth: "26 mm"              # along the perceived axis: 1 mm past the cells' 25 mm success depth (bores 30 mm)
  insert_stiffness: ["200 N/m", "200 N/m", 0, "2 N m/rad", "2 N m/rad", "2 N m/rad"]
  insert_damping: ["400 N s/m", "400 N s/m", "400 N s/m", "0.1 N m s/rad", "0.1 N m s/rad", "0.1 N m s/rad"]
root:
  sequence:
    - skill: ApproachHole
      with: {height: "5 mm", tolerance: "0.3 mm", angle_tolerance: "0.5 deg"}
      timeout: "4 s"
    - fallback:
        - skill: Insert
          name: nominal_insert
          with:
            push_force: "${push}"
            depth: "${depth}"
            stiffness: "${insert_stiffness}"
            damping: "${insert_damping}"
          guard:
            condition: NoPersistentWrenchError
            with: {force_tolerance: "5 N", torque_tolerance: "0.3 N m", persistence: "0.3 s"}
          timeout: "5 s"
        - sequence:
            - fallback:
                - include: exceptions/verification.yaml
                  with: {push_force: "${push}", d_x: "${sweep}", d_y: "${sweep}"}
                - include: "exceptions/${search}.yaml"
                  with: {push_force: "${push}"}
              name: exception_strategies
            - skill: Insert
              name: insert_again
              with:
                push_force: "${push}"
                depth: "${depth}"
                stiffness: "${insert_stiffness}"
                damping: "${insert_damping}"
              timeout: "5 s"
          name: recover
      name: nominal_or_exceptions
  guard:
    condition: ForceBelow
    with: {max_force: "${force_limit}"}
  name: cranfield
