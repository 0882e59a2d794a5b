pegbt: 1
name: include_shared_blackboard
doc: "share_blackboard: the included tree writes the including tree's key."
root:
  sequence:
    - include: parts/count.yaml
      share_blackboard: true
    - condition: ScriptCondition
      with: {code: "count == 1"}
