pegbt: 1
name: cranfield_insertion
doc: >-
  Nominal insertion at the perceived hole of a Cranfield plate; on a persistent force/torque
  error, the exception strategies of 003 (verification, then a search), then insertion again.
cell: ../sim/cells/cranfield.yaml
params:
  force_limit: "50 N"
  push: "10 N"
  search: stochastic_search   # or spiral_search: the file under exceptions/
  sweep: "4 mm"               # d_x = d_y of the verification
root:
  sequence:
    - skill: ApproachHole
      with: {height: "5 mm", tolerance: "0.3 mm", angle_tolerance: "0.5 deg"}
      timeout: "4 s"
    - fallback:
        - skill: Insert
          name: nominal_insert
          with: {force: "${push}", damping: "400 N s/m"}
          guard:
            condition: NoPersistentWrenchError
            with: {force_tolerance: "5 N", torque_tolerance: "0.3 N m", persistence: "0.3 s"}
          timeout: "5 s"
        - sequence:
            - fallback:
                - include: exceptions/verification.yaml
                  with: {force: "${push}", d_x: "${sweep}", d_y: "${sweep}"}
                - include: "exceptions/${search}.yaml"
                  with: {force: "${push}"}
              name: exception_strategies
            - skill: Insert
              name: insert_again
              with: {force: "${push}", damping: "400 N s/m"}
              timeout: "5 s"
          name: recover
      name: nominal_or_exceptions
  guard:
    condition: ForceBelow
    with: {limit: "${force_limit}"}
  name: cranfield
