pegbt: 1
name: script_short_circuit
doc: "pegbt's && and || evaluate their right side only when it decides, BT.CPP's both sides: the export writes each as a conditional, which BT.CPP evaluates lazily, so the unset key is never read."
root:
  sequence:
    - skill: Script
      with: {code: "x := 1"}
    - fallback:
        - skill: Succeed
        - skill: Script
          with: {code: "y := 1"}
    - condition: ScriptCondition
      with: {code: "x == 1 || y == 2"}
