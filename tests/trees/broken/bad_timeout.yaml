# expect: 6:12: timeout: '5 mm' is a length, expected a time
pegbt: 1
name: timeout
root:
  skill: Succeed
  timeout: 5 mm
