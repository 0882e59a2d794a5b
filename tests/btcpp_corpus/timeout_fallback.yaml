pegbt: 1
name: timeout_fallback
doc: "A timed-out child lets a fallback try the next one in the same tick."
root:
  fallback:
    - skill: Wait
      with: {duration: "1 s"}
      timeout: "0.2 s"
    - {skill: Wait, with: {duration: "0.1 s"}}
