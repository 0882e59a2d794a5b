pegbt: 1
name: failure_if_condition_node
doc: "failure_if with a CheckBlackboard condition."
root:
  sequence:
    - skill: SetBlackboard
      with: {key: mode, value: "abort"}
    - skill: Succeed
      failure_if: {condition: CheckBlackboard, with: {key: mode, equals: "abort"}}
