pegbt: 1
name: force_failure
doc: "force: failure after a success."
root:
  fallback:
    - skill: Wait
      with: {duration: "0.05 s"}
      force: failure
    - skill: Succeed
