# expect: 8:5: a guard is a condition node (condition: NAME)
pegbt: 1
name: guard
root:
  skill: Wait
  with: {duration: 1}
  guard:
    skill: Succeed
