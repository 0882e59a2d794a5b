pegbt: 1
name: script_typed_entry
doc: "An entry keeps the type of its first value in BT.CPP: an integer entry refuses a decimal added to it (BT.CPP throws); pegbt lets any value replace any other."
root:
  sequence:
    - skill: Script
      with: {code: "n := 0; n += 0.5"}
    - condition: ScriptCondition
      with: {code: "n == 0.5"}
