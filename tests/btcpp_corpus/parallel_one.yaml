pegbt: 1
name: parallel_one
doc: "A parallel with policy one succeeds with its first child and halts the other."
root:
  parallel:
    - {skill: Wait, with: {duration: "0.1 s"}}
    - {skill: Wait, with: {duration: "0.3 s"}}
  policy: one
