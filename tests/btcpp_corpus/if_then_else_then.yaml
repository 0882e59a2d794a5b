pegbt: 1
name: if_then_else_then
doc: "IfThenElse runs the then branch when the condition holds."
root:
  sequence:
    - skill: Script
      with: {code: "go := true"}
    - if_then_else:
        - condition: ScriptCondition
          with: {code: "go"}
        - {skill: Wait, with: {duration: "0.1 s"}}
        - skill: Fail
