pegbt: 1
name: script_then_check
doc: "A value a Script writes, read by CheckBlackboard."
root:
  sequence:
    - skill: Script
      with: {code: "level := 3"}
    - condition: CheckBlackboard
      with: {key: level, equals: 3}
