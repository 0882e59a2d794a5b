pegbt: 1
name: perturbation_insertion
doc: Keyhole insertion by perturbation patterns under hybrid force-position control (paper 001), stages switched automatically, reorientation as fallback.
cell: ../sim/cells/keyhole.yaml
params:
  force_limit: "60 N"
  push_force: "10 N"
  rub_range: "15 deg"
root:
  fallback:
    - sequence:
        - condition: AxialErrorBelow
          with: {max_axial_error: "${rub_range}"}
        - include: perturbation/stages.yaml
          with: {push_force: "${push_force}"}
          remap: {slot_offset: slot_offset}  # the slot TurnToKey finds: Reorient and the checks read it
      name: as_is
    - sequence:
        - skill: Reorient
          with: {height: "4 mm", angle_tolerance: "0.3 deg"}
          timeout: "3 s"
        - include: perturbation/stages.yaml
          with: {push_force: "${push_force}"}
          remap: {slot_offset: slot_offset}
      name: reorientation
    - sequence:  # where the stages' own recovery ends: the hole beyond the spiral's reach (003)
        - condition: AxialErrorBelow  # a key the wrist could not turn needs no search
          with: {max_axial_error: "${rub_range}"}
        - include: exceptions/stochastic_search.yaml  # pegbt's points in the circle: this branch is pegbt's
          with: {push_force: "${push_force}", walk: points}
        - include: perturbation/stages.yaml
          with: {push_force: "${push_force}"}
          remap: {slot_offset: slot_offset}
      name: exception_strategies
  guard:
    condition: ForceBelow
    with: {max_force: "${force_limit}"}
  name: perturbation_insertion
