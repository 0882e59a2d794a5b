pegbt: 1
name: switch_seven_cases
doc: "A switch of seven cases: Switch6 chains a further switch in its default place."
root:
  sequence:
    - skill: Script
      with: {code: "n := 7"}
    - switch:
        key: n
        cases:
          "1": {skill: Wait, with: {duration: "0.01 s"}}
          "2": {skill: Wait, with: {duration: "0.02 s"}}
          "3": {skill: Wait, with: {duration: "0.03 s"}}
          "4": {skill: Wait, with: {duration: "0.04 s"}}
          "5": {skill: Wait, with: {duration: "0.05 s"}}
          "6": {skill: Wait, with: {duration: "0.06 s"}}
          "7": {skill: Wait, with: {duration: "0.07 s"}}
        default: {skill: Wait, with: {duration: "0.3 s"}}
