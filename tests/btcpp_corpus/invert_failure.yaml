pegbt: 1
name: invert_failure
doc: "invert turns a failure into a success."
root:
  skill: Fail
  invert: true
