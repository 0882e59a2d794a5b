pegbt: 1
name: reactive_sequence_success
doc: "A reactive sequence whose condition holds throughout succeeds with its child."
root:
  sequence:
    - skill: Script
      with: {code: "ok := true"}
    - reactive_sequence:
        - condition: ScriptCondition
          with: {code: "ok"}
        - {skill: Wait, with: {duration: "0.2 s"}}
