pegbt: 1
name: repeat_waits
doc: "repeat: 3 of a 0.1 s wait ends at 0.3 s: each cycle starts in the tick the last one ended."
root:
  skill: Wait
  with: {duration: "0.1 s"}
  repeat: 3
