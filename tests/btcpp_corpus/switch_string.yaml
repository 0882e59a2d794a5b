pegbt: 1
name: switch_string
doc: "A switch on a string picks the matching case."
root:
  sequence:
    - skill: Script
      with: {code: "mode := 'spiral'"}
    - switch:
        key: mode
        cases:
          "linear": {skill: Wait, with: {duration: "0.1 s"}}
          "spiral": {skill: Wait, with: {duration: "0.2 s"}}
        default: {skill: Wait, with: {duration: "0.3 s"}}
