pegbt: 1
name: count
doc: Counts once on its own blackboard.
root:
  sequence:
    - skill: Script
      with: {code: "count := 0"}
    - skill: Script
      with: {code: "count += 1"}
