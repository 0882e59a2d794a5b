pegbt: 1
name: failure_if_script
doc: "failure_if: FAILURE without starting the node."
root:
  sequence:
    - skill: Script
      with: {code: "broken := true"}
    - skill: Wait
      with: {duration: "0.1 s"}
      failure_if: {condition: ScriptCondition, with: {code: "broken"}}
