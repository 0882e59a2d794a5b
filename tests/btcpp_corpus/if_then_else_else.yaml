pegbt: 1
name: if_then_else_else
doc: "IfThenElse runs the else branch when the condition fails."
root:
  sequence:
    - skill: Script
      with: {code: "go := false"}
    - if_then_else:
        - condition: ScriptCondition
          with: {code: "go"}
        - skill: Fail
        - {skill: Wait, with: {duration: "0.1 s"}}
