pegbt: 1
name: parallel_unreachable
doc: "A parallel fails as soon as success can no longer be reached."
root:
  parallel:
    - skill: Fail
    - {skill: Wait, with: {duration: "0.2 s"}}
    - {skill: Wait, with: {duration: "0.3 s"}}
  success_count: 3
  failure_count: 3
