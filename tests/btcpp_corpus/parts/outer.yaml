pegbt: 1
name: outer
doc: Includes count.yaml, its count crossing as `result`.
root:
  sequence:
    - include: count.yaml
      remap: {count: result}
    - skill: Succeed
