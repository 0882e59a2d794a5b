pegbt: 1
name: parallel_all
doc: "A parallel with policy all succeeds when every child has."
root:
  parallel:
    - {skill: Wait, with: {duration: "0.1 s"}}
    - {skill: Wait, with: {duration: "0.2 s"}}
  policy: all
