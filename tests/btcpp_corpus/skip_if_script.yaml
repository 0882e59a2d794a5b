pegbt: 1
name: skip_if_script
doc: "skip_if with a ScriptCondition: the node is skipped and the sequence steps over it."
root:
  sequence:
    - skill: Script
      with: {code: "skip := true"}
    - skill: Fail
      skip_if: {condition: ScriptCondition, with: {code: "skip"}}
    - {skill: Wait, with: {duration: "0.1 s"}}
