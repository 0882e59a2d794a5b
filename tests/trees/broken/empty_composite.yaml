# expect: 5:13: empty sequence: it needs at least one child
pegbt: 1
name: empty
root:
  sequence: []
