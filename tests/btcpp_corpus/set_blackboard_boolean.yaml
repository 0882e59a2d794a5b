pegbt: 1
name: set_blackboard_boolean
doc: "SetBlackboard of a boolean, read by CheckBlackboard."
root:
  sequence:
    - skill: SetBlackboard
      with: {key: done, value: true}
    - condition: CheckBlackboard
      with: {key: done, equals: true}
