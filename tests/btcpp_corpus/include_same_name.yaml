pegbt: 1
name: include_same_name
doc: "The same file included under three parents, each include named alike (trees/perturbation_insertion.yaml's case): BT.CPP needs unique SubTree paths."
root:
  sequence:
    - sequence:
        - include: parts/pause.yaml
          name: stage
      name: first
    - sequence:
        - include: parts/pause.yaml
          name: stage
      name: second
    - fallback:
        - include: parts/pause.yaml
          name: stage
      name: third
