# expect: 6:38: numbers must be finite, got .inf
pegbt: 1
name: infinite_wait
root:
  sequence:
    - {skill: Wait, with: {duration: .inf}}
