# expect: 6:3: a node has exactly one kind, this one has 'sequence' and 'skill'
pegbt: 1
name: two
root:
  sequence: [{skill: Succeed}]
  skill: Succeed
