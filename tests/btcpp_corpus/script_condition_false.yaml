pegbt: 1
name: script_condition_false
doc: "A ScriptCondition that is false fails."
root:
  sequence:
    - skill: Script
      with: {code: "n := 2"}
    - condition: ScriptCondition
      with: {code: "n >= 3"}
