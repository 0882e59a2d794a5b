pegbt: 1
name: include_guarded
doc: "A guard written on an include reads the including scope."
root:
  sequence:
    - skill: Script
      with: {code: "ok := true"}
    - include: parts/pause.yaml
      guard: {condition: ScriptCondition, with: {code: "ok"}}
