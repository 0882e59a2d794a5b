pegbt: 1
name: skip_if_condition_node
doc: "skip_if with a condition other than ScriptCondition: an IfThenElse ticks it as the node starts."
root:
  sequence:
    - skill: SetBlackboard
      with: {key: skip, value: "yes"}
    - skill: Fail
      skip_if: {condition: CheckBlackboard, with: {key: skip, equals: "yes"}}
    - {skill: Wait, with: {duration: "0.1 s"}}
