pegbt: 1
name: repeat_stops_on_failure
doc: "A repeat fails at its child's first failure."
root:
  sequence:
    - skill: Script
      with: {code: "n := 0"}
    - sequence:
        - skill: Script
          with: {code: "n += 1"}
        - condition: ScriptCondition
          with: {code: "n < 3"}
      repeat: 10
