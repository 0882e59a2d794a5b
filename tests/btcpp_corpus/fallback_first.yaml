pegbt: 1
name: fallback_first
doc: "A fallback ends at its first success."
root:
  fallback:
    - skill: Succeed
    - {skill: Wait, with: {duration: "0.1 s"}}
