pegbt: 1
name: invert_success
doc: "invert turns a success into a failure."
root:
  fallback:
    - {skill: Wait, with: {duration: "0.1 s"}, invert: true}
    - skill: Succeed
