pegbt: 1
name: include_basic
doc: "An include with its own blackboard: a key crosses back through the remap."
root:
  sequence:
    - include: parts/count.yaml
      remap: {count: total}
    - condition: ScriptCondition
      with: {code: "total == 1"}
