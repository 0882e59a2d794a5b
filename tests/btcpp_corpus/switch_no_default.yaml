pegbt: 1
name: switch_no_default
doc: "A switch with no match and no default fails."
root:
  sequence:
    - skill: Script
      with: {code: "mode := 'other'"}
    - switch:
        key: mode
        cases:
          "linear": {skill: Wait, with: {duration: "0.1 s"}}
          "spiral": {skill: Wait, with: {duration: "0.2 s"}}
