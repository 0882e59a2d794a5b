pegbt: 1
name: script_ternary
doc: "The conditional operator."
root:
  sequence:
    - skill: Script
      with: {code: "n := 4; big := n > 3 ? 'yes' : 'no'"}
    - condition: ScriptCondition
      with: {code: "big == 'yes'"}
