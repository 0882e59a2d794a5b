pegbt: 1
name: delay_then_run
doc: "delay holds RUNNING, then the node starts in the same tick the time is up."
root:
  skill: Wait
  with: {duration: "0.1 s"}
  delay: "0.2 s"
