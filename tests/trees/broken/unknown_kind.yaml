# expect: 5:3: unknown key 'sequnce' (did you mean 'sequence'?)
pegbt: 1
name: typo
root:
  sequnce:
    - skill: Succeed
