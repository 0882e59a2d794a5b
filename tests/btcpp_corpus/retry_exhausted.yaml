pegbt: 1
name: retry_exhausted
doc: "A retry fails after its last attempt."
root:
  sequence:
    - {skill: Wait, with: {duration: "0.05 s"}}
    - skill: Fail
  retry: 3
