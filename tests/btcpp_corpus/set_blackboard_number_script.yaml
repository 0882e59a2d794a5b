pegbt: 1
name: set_blackboard_number_script
doc: "SetBlackboard of a number read by a script: BT.CPP's SetBlackboard would store the text '3'; the export writes a Script, which keeps the number."
root:
  sequence:
    - skill: SetBlackboard
      with: {key: count, value: 3}
    - condition: ScriptCondition
      with: {code: "count + 1 == 4"}
