# expect: 6:14: unknown skill 'Wiat' (did you mean 'Wait'?)
pegbt: 1
name: typo
root:
  sequence:
    - skill: Wiat
      with: {duration: 1}
