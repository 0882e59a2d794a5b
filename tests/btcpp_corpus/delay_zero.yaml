pegbt: 1
name: delay_zero
doc: "delay of 0 s starts the node at once."
root:
  skill: Succeed
  delay: "0 s"
