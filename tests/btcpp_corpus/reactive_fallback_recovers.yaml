pegbt: 1
name: reactive_fallback_recovers
doc: "A reactive fallback runs its second child while the first fails and stops it once the first succeeds."
root:
  sequence:
    - skill: Script
      with: {code: "done := false"}
    - parallel:
        - sequence:
            - {skill: Wait, with: {duration: "0.1 s"}}
            - skill: Script
              with: {code: "done = true"}
        - reactive_fallback:
            - condition: ScriptCondition
              with: {code: "done"}
            - {skill: Wait, with: {duration: "1 s"}}
      policy: all
