pegbt: 1
name: sequence_failure
doc: "A sequence stops at its first failure; the child after it never starts."
root:
  sequence:
    - {skill: Wait, with: {duration: "0.05 s"}}
    - skill: Fail
    - {skill: Wait, with: {duration: "0.1 s"}}
