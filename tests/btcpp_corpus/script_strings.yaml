pegbt: 1
name: script_strings
doc: "Joining strings."
root:
  sequence:
    - skill: Script
      with: {code: "s := 'peg'; t := s + 'hole'"}
    - condition: ScriptCondition
      with: {code: "t == 'peghole'"}
