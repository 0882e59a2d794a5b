pegbt: 1
name: recover
params:
  pause: "1 s"
root:
  skill: Wait
  with: {duration: "${pause}"}
