pegbt: 1
name: switch_changes_case
doc: "A switch whose value changes while a case runs halts it and runs the new one."
root:
  sequence:
    - skill: Script
      with: {code: "mode := 'a'"}
    - parallel:
        - sequence:
            - {skill: Wait, with: {duration: "0.1 s"}}
            - skill: Script
              with: {code: "mode = 'b'"}
        - switch:
            key: mode
            cases:
              "a": {skill: Wait, with: {duration: "1 s"}}
              "b": {skill: Wait, with: {duration: "0.2 s"}}
      policy: all
