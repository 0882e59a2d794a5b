pegbt: 1
name: while_do_else_switches
doc: "WhileDoElse halts do and runs else when the condition turns false."
root:
  sequence:
    - skill: Script
      with: {code: "go := true"}
    - parallel:
        - sequence:
            - {skill: Wait, with: {duration: "0.1 s"}}
            - skill: Script
              with: {code: "go = false"}
        - while_do_else:
            - condition: ScriptCondition
              with: {code: "go"}
            - {skill: Wait, with: {duration: "1 s"}}
            - {skill: Wait, with: {duration: "0.2 s"}}
      policy: all
