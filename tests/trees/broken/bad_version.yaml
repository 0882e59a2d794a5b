# expect: 2:8: unsupported format version 2
pegbt: 2
name: future
root:
  skill: Succeed
