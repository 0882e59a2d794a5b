# expect: 7:3: 'with' sets parameters of skill, condition and include nodes, not sequence
pegbt: 1
name: with_composite
root:
  sequence:
    - skill: Succeed
  with: {duration: 1}
