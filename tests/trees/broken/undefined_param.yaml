# expect: 8:20: undefined param '${pase}' (did you mean 'pause'?)
pegbt: 1
name: refs
params:
  pause: "1 s"
root:
  skill: Wait
  with: {duration: "${pase}"}
