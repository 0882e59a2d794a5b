pegbt: 1
name: recover
doc: Wait a little, then mark the task done.
params:
  pause: "1 s"
root:
  sequence:
    - skill: Wait
      with: {duration: "${pause}"}
    - skill: SetBlackboard
      with: {key: done, value: true}
