# expect: 5:14: unknown condition 'CheckBlackbord' (did you mean 'CheckBlackboard'?)
pegbt: 1
name: typo
root:
  condition: CheckBlackbord
  with: {key: done, equals: true}
