pegbt: 1
name: include_same_name_nested
doc: "Includes named alike inside an included tree, the main tree's root guarded: unique SubTree paths in every BehaviorTree."
root:
  sequence:
    - include: parts/twice.yaml
    - sequence:
        - include: parts/pause.yaml
          name: stage
      name: c
    - fallback:
        - include: parts/pause.yaml
          name: stage
      name: d
  guard: {condition: ScriptCondition, with: {code: "true"}}
