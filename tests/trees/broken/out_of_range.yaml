# expect: 6:20: duration: -1 is out of range
pegbt: 1
name: range
root:
  skill: Wait
  with: {duration: "-1 s"}
