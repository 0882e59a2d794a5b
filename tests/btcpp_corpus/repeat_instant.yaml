pegbt: 1
name: repeat_instant
doc: "repeat of an instant child runs every cycle in one tick."
root:
  sequence:
    - skill: Script
      with: {code: "n := 0"}
    - skill: Script
      with: {code: "n += 1"}
      repeat: 5
    - condition: ScriptCondition
      with: {code: "n == 5"}
