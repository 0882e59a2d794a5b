# expect: 6:16: include file not found: tests/trees/broken/parts/not_there.yaml
pegbt: 1
name: includes
root:
  sequence:
    - include: parts/not_there.yaml
