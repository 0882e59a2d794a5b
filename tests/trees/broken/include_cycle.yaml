# expect: parts/cycle_b.yaml:5:16: include cycle: include_cycle.yaml -> cycle_b.yaml -> include_cycle.yaml
pegbt: 1
name: cycle_a
root:
  sequence:
    - include: parts/cycle_b.yaml
