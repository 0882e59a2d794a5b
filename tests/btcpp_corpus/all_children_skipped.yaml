pegbt: 1
name: all_children_skipped
doc: "A sequence whose children are all skipped is skipped itself; the fallback steps over it."
root:
  fallback:
    - sequence:
        - skill: Fail
          skip_if: {condition: ScriptCondition, with: {code: "true"}}
        - skill: Fail
          skip_if: {condition: ScriptCondition, with: {code: "true"}}
    - skill: Succeed
