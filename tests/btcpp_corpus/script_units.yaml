pegbt: 1
name: script_units
doc: "A quantity in a script is exported as its SI number."
root:
  sequence:
    - skill: Script
      with: {code: "travel := 0.0; travel += 0.5 mm; travel += 1.5 mm"}
    - condition: ScriptCondition
      with: {code: "travel > 1.9 mm && travel < 2.1 mm"}
