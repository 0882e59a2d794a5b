pegbt: 1
name: keep_running_until_failure
doc: "RUNNING while the child succeeds, FAILURE when it fails."
root:
  sequence:
    - skill: Script
      with: {code: "n := 0"}
    - sequence:
        - skill: Script
          with: {code: "n += 1"}
        - condition: ScriptCondition
          with: {code: "n < 3"}
      keep_running_until_failure: true
