# expect: 7:10: 'remap' must map blackboard key names to new names
pegbt: 1
name: remap
root:
  skill: SetBlackboard
  with: {key: done, value: true}
  remap: [done, finished]
