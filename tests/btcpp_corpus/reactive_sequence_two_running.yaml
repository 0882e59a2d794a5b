pegbt: 1
name: reactive_sequence_two_running
doc: "Two children that stay RUNNING under a reactive sequence: BT.CPP 4.10 loads it (throw_if_multiple_running is false) and each tick the second runs after the first."
root:
  reactive_sequence:
    - {skill: Wait, with: {duration: "0.1 s"}}
    - {skill: Wait, with: {duration: "0.1 s"}}
