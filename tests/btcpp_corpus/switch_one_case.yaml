pegbt: 1
name: switch_one_case
doc: "A switch of one case (exported as that case twice)."
root:
  sequence:
    - skill: Script
      with: {code: "mode := 'a'"}
    - switch:
        key: mode
        cases:
          "a": {skill: Wait, with: {duration: "0.1 s"}}
