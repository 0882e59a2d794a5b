pegbt: 1
name: skip_if_not_held
doc: "skip_if that does not hold: the node runs."
root:
  sequence:
    - skill: Script
      with: {code: "skip := false"}
    - skill: Wait
      with: {duration: "0.1 s"}
      skip_if: {condition: ScriptCondition, with: {code: "skip"}}
