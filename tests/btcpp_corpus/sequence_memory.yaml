pegbt: 1
name: sequence_memory
doc: "A memory sequence does not tick a finished child again while a later one runs."
root:
  sequence:
    - skill: Script
      with: {code: "n := 0"}
    - skill: Script
      with: {code: "n += 1"}
    - {skill: Wait, with: {duration: "0.1 s"}}
    - condition: ScriptCondition
      with: {code: "n == 1"}
