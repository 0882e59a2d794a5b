# expect: 6:7: CheckBlackboard reads blackboard key 'done', but nothing writes or initialises it
pegbt: 1
name: blackboard
root:
  sequence:
    - condition: CheckBlackboard
      with: {key: done, equals: true}
