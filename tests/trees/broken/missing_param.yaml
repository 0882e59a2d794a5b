# expect: 6:14: Wait: missing required parameter 'duration'
pegbt: 1
name: missing
root:
  sequence:
    - skill: Wait
