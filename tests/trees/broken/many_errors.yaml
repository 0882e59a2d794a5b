# expect: 9:14: unknown skill 'Wiat'
# expect: 11:24: 'abc' is not a number with a unit
# expect: 12:7: unknown key 'retyr' (did you mean 'retry'?)
# expect: 13:17: empty fallback
pegbt: 1
name: many
root:
  sequence:
    - skill: Wiat
    - skill: Wait
      with: {duration: abc}
      retyr: 2
    - fallback: []
