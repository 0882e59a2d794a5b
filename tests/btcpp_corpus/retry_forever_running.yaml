pegbt: 1
name: retry_forever_running
doc: "retry -1 of a child that runs: one attempt per run."
root:
  sequence:
    - skill: Script
      with: {code: "n := 0"}
    - sequence:
        - skill: Wait
          with: {duration: "0.05 s"}
        - skill: Script
          with: {code: "n += 1"}
        - condition: ScriptCondition
          with: {code: "n >= 3"}
      retry: -1
