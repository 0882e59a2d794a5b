pegbt: 1
name: success_if_condition_node
doc: "success_if with a CheckBlackboard condition that does not hold: the node runs."
root:
  sequence:
    - skill: SetBlackboard
      with: {key: mode, value: "run"}
    - skill: Wait
      with: {duration: "0.1 s"}
      success_if: {condition: CheckBlackboard, with: {key: mode, equals: "done"}}
