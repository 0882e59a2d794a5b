pegbt: 1
name: parallel_failure
doc: "A parallel fails at its first failure and halts the running child."
root:
  parallel:
    - {skill: Wait, with: {duration: "0.2 s"}}
    - sequence:
        - {skill: Wait, with: {duration: "0.05 s"}}
        - skill: Fail
