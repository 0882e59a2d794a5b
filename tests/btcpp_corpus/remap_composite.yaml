pegbt: 1
name: remap_composite
doc: "A composite's remap renames the keys of the leaves below it."
root:
  sequence:
    - sequence:
        - skill: Script
          with: {code: "count := 5"}
      remap: {count: total}
    - condition: ScriptCondition
      with: {code: "total == 5"}
