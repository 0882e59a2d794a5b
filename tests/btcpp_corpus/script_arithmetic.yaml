pegbt: 1
name: script_arithmetic
doc: "Script arithmetic and a comparison."
root:
  sequence:
    - skill: Script
      with: {code: "a := 2; b := a * 3 + 1; c := b / 2"}
    - condition: ScriptCondition
      with: {code: "b == 7 && c == 3.5"}
