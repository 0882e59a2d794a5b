pegbt: 1
name: success_if_script
doc: "success_if: SUCCESS without starting the node."
root:
  sequence:
    - skill: Script
      with: {code: "done := true"}
    - skill: Fail
      success_if: {condition: ScriptCondition, with: {code: "done"}}
