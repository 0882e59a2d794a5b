pegbt: 1
name: guard_breaks
doc: "A guard whose condition turns false stops its node, which fails."
root:
  sequence:
    - skill: Script
      with: {code: "ok := true"}
    - parallel:
        - sequence:
            - {skill: Wait, with: {duration: "0.1 s"}}
            - skill: Script
              with: {code: "ok = false"}
        - skill: Wait
          with: {duration: "1 s"}
          guard: {condition: ScriptCondition, with: {code: "ok"}}
      policy: all
