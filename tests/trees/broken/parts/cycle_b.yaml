pegbt: 1
name: cycle_b
root:
  sequence:
    - include: ../include_cycle.yaml
