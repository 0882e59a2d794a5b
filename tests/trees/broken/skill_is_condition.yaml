# expect: 8:14: 'CheckBlackboard' is a condition: write 'condition: CheckBlackboard'
pegbt: 1
name: wrong_kind
root:
  sequence:
    - skill: SetBlackboard
      with: {key: done, value: true}
    - skill: CheckBlackboard
      with: {key: done, equals: true}
