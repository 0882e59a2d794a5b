pegbt: 1
name: timeout_expires
doc: "A timeout fails a child still running when the time is up."
root:
  skill: Wait
  with: {duration: "1 s"}
  timeout: "0.5 s"
