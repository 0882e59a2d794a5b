pegbt: 1
name: switch_number
doc: "A switch on a number picks the matching case."
root:
  sequence:
    - skill: Script
      with: {code: "count := 2"}
    - switch:
        key: count
        cases:
          "1": {skill: Wait, with: {duration: "0.1 s"}}
          "2": {skill: Wait, with: {duration: "0.2 s"}}
        default: {skill: Wait, with: {duration: "0.3 s"}}
