pegbt: 1
name: switch_default
doc: "A switch with no matching case runs its default."
root:
  sequence:
    - skill: Script
      with: {code: "mode := 'other'"}
    - switch:
        key: mode
        cases:
          "linear": {skill: Wait, with: {duration: "0.1 s"}}
          "spiral": {skill: Wait, with: {duration: "0.2 s"}}
        default: {skill: Wait, with: {duration: "0.3 s"}}
