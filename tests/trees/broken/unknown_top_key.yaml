# expect: 4:1: unknown top-level key 'parms' (did you mean 'params'?)
pegbt: 1
name: typo
parms:
  pause: 1
root:
  skill: Succeed
