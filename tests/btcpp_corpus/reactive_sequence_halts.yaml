pegbt: 1
name: reactive_sequence_halts
doc: "A reactive sequence ticks its condition every tick and halts the running child when it turns false."
root:
  sequence:
    - skill: Script
      with: {code: "stop := false"}
    - parallel:
        - sequence:
            - {skill: Wait, with: {duration: "0.1 s"}}
            - skill: Script
              with: {code: "stop = true"}
        - reactive_sequence:
            - condition: ScriptCondition
              with: {code: "!stop"}
            - {skill: Wait, with: {duration: "1 s"}}
      policy: all
