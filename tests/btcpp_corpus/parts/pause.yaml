pegbt: 1
name: pause
doc: A wait of `pause`.
params:
  pause: "0.05 s"
root:
  sequence:
    - skill: Wait
      with: {duration: "${pause}"}
    - skill: Succeed
