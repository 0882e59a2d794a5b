pegbt: 1
name: include_nested
doc: "An included tree that includes another, remaps composed."
root:
  sequence:
    - include: parts/outer.yaml
      remap: {result: answer}
    - condition: ScriptCondition
      with: {code: "answer == 1"}
