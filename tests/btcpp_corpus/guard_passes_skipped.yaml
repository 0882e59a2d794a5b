pegbt: 1
name: guard_passes_skipped
doc: "A guard passes a skipped node on as skipped, not as a success: the fallback steps over it."
root:
  sequence:
    - skill: Script
      with: {code: "ok := true; skip := true"}
    - fallback:
        - sequence:
            - skill: Fail
              skip_if: {condition: ScriptCondition, with: {code: "skip"}}
          guard: {condition: ScriptCondition, with: {code: "ok"}}
        - skill: Fail
