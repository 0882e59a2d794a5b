pegbt: 1
name: set_blackboard_string
doc: "SetBlackboard of a string, read by CheckBlackboard."
root:
  sequence:
    - skill: SetBlackboard
      with: {key: mode, value: "spiral"}
    - condition: CheckBlackboard
      with: {key: mode, equals: "spiral"}
