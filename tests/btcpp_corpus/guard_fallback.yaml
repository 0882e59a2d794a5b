pegbt: 1
name: guard_fallback
doc: "A failed guard lets the fallback above take its next branch."
root:
  sequence:
    - skill: Script
      with: {code: "ok := false"}
    - fallback:
        - skill: Wait
          with: {duration: "1 s"}
          guard: {condition: ScriptCondition, with: {code: "ok"}}
        - {skill: Wait, with: {duration: "0.1 s"}}
