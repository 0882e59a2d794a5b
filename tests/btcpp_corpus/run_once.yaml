pegbt: 1
name: run_once
doc: "run_once runs its node once; afterwards it is skipped."
root:
  sequence:
    - skill: Script
      with: {code: "n := 0; m := 0"}
    - sequence:
        - skill: Script
          with: {code: "n += 1"}
          run_once: true
        - skill: Script
          with: {code: "m += 1"}
      repeat: 3
    - condition: ScriptCondition
      with: {code: "n == 1 && m == 3"}
