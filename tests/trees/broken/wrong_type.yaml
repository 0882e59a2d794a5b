# expect: 7:18: Fail: reason: expected a string, got 3
# expect: 8:10: retry: expected an integer, got 'three'
pegbt: 1
name: types
root:
  skill: Fail
  with: {reason: 3}
  retry: three
