pegbt: 1
name: check_blackboard_fails
doc: "CheckBlackboard of another value fails."
root:
  sequence:
    - skill: SetBlackboard
      with: {key: mode, value: "linear"}
    - condition: CheckBlackboard
      with: {key: mode, equals: "spiral"}
