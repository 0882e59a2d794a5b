pegbt: 1
name: if_then_no_else
doc: "IfThenElse without an else fails when the condition fails."
root:
  sequence:
    - skill: Script
      with: {code: "go := false"}
    - if_then_else:
        - condition: ScriptCondition
          with: {code: "go"}
        - {skill: Wait, with: {duration: "0.1 s"}}
