pegbt: 1
name: while_do_no_else
doc: "WhileDoElse without else fails when the condition fails."
root:
  sequence:
    - skill: Script
      with: {code: "go := false"}
    - while_do_else:
        - condition: ScriptCondition
          with: {code: "go"}
        - {skill: Wait, with: {duration: "0.1 s"}}
