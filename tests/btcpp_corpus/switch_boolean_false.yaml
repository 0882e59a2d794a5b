pegbt: 1
name: switch_boolean_false
doc: "A switch on a boolean set by a script: case false."
root:
  sequence:
    - skill: Script
      with: {code: "flag := false"}
    - switch:
        key: flag
        cases:
          "true": {skill: Wait, with: {duration: "0.1 s"}}
          "false": {skill: Wait, with: {duration: "0.2 s"}}
        default: {skill: Wait, with: {duration: "0.3 s"}}
