# expect: 5:6: param 'b' refers to a param; params take plain values
pegbt: 1
name: refs
params:
  b: "${a}"
  a: 1
root:
  skill: Succeed
