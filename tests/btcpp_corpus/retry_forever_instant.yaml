pegbt: 1
name: retry_forever_instant
doc: "retry -1 of a child that finishes in its first tick: pegbt starts one attempt per tick, BT.CPP loops within the tick."
root:
  sequence:
    - skill: Script
      with: {code: "n := 0"}
    - sequence:
        - skill: Script
          with: {code: "n += 1"}
        - condition: ScriptCondition
          with: {code: "n >= 4"}
      retry: -1
