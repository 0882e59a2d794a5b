pegbt: 1
name: script_precedence
doc: "&& binds tighter than || (BT.CPP 4.10's parser, as pegbt's)."
root:
  sequence:
    - skill: Script
      with: {code: "a := true; b := false"}
    - condition: ScriptCondition
      with: {code: "a || b && b"}
    - condition: ScriptCondition
      with: {code: "!(b && b || a) == false"}
