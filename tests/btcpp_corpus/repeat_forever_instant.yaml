pegbt: 1
name: repeat_forever_instant
doc: "repeat -1 of an instant child: pegbt one cycle per tick, BT.CPP within the tick."
root:
  sequence:
    - skill: Script
      with: {code: "n := 0"}
    - sequence:
        - skill: Script
          with: {code: "n += 1"}
        - condition: ScriptCondition
          with: {code: "n < 4"}
      repeat: -1
