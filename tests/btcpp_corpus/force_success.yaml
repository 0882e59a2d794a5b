pegbt: 1
name: force_success
doc: "force: success after a failure."
root:
  sequence:
    - skill: Fail
      force: success
    - {skill: Wait, with: {duration: "0.05 s"}}
