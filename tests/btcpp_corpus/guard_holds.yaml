pegbt: 1
name: guard_holds
doc: "A guard whose condition holds lets its node run to its end."
root:
  sequence:
    - skill: Script
      with: {code: "ok := true"}
    - skill: Wait
      with: {duration: "0.2 s"}
      guard: {condition: ScriptCondition, with: {code: "ok"}}
