pegbt: 1
name: retry_succeeds
doc: "A retry starts a failed attempt again, in the same tick."
root:
  sequence:
    - skill: Script
      with: {code: "n := 0"}
    - sequence:
        - skill: Script
          with: {code: "n += 1"}
        - condition: ScriptCondition
          with: {code: "n >= 3"}
      retry: 5
