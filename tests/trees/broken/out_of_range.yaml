# expect: 6:20: Wait: duration: -1 s is out of range (at least 0 s)
pegbt: 1
name: range
root:
  skill: Wait
  with: {duration: "-1 s"}
