pegbt: 1
name: while_do_else_do
doc: "WhileDoElse runs do while the condition holds."
root:
  sequence:
    - skill: Script
      with: {code: "go := true"}
    - while_do_else:
        - condition: ScriptCondition
          with: {code: "go"}
        - {skill: Wait, with: {duration: "0.1 s"}}
        - skill: Fail
