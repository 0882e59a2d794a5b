# expect: 8:11: parallel policy must be 'all' or 'one', got 'any'
pegbt: 1
name: policy
root:
  parallel:
    - skill: Succeed
    - skill: Succeed
  policy: any
