pegbt: 1
name: root_skipped
doc: "A root whose skip_if holds: the tree is skipped."
root:
  skill: Fail
  skip_if: {condition: ScriptCondition, with: {code: "true"}}
