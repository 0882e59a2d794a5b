pegbt: 1
name: include_scoped
doc: "An include without a remap keeps its keys: the including tree's key is untouched."
root:
  sequence:
    - skill: Script
      with: {code: "count := 10"}
    - include: parts/count.yaml
    - condition: ScriptCondition
      with: {code: "count == 10"}
