pegbt: 1
name: timeout_not_reached
doc: "A child that finishes before its timeout keeps its outcome."
root:
  skill: Wait
  with: {duration: "0.1 s"}
  timeout: "0.5 s"
