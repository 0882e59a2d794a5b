pegbt: 1
name: fallback_second
doc: "A fallback tries the next child after a failure."
root:
  fallback:
    - sequence:
        - {skill: Wait, with: {duration: "0.05 s"}}
        - skill: Fail
    - {skill: Wait, with: {duration: "0.1 s"}}
