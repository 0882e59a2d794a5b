pegbt: 1
name: parallel_counts
doc: "A parallel of three needing two successes and allowing one failure."
root:
  parallel:
    - {skill: Wait, with: {duration: "0.1 s"}}
    - skill: Fail
    - {skill: Wait, with: {duration: "0.2 s"}}
  success_count: 2
  failure_count: 2
