pegbt: 1
name: sequence_success
doc: "A sequence whose children all succeed, one after a wait."
root:
  sequence:
    - {skill: Wait, with: {duration: "0.1 s"}}
    - skill: Succeed
