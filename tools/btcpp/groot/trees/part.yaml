pegbt: 1
name: part
doc: "An included tree for the Groot2 golden case - a pause, then a mark on its own blackboard."
params:
  pause: "0.1 s"
root:
  sequence:
    - skill: Wait
      with: {duration: "${pause}"}
    - skill: SetBlackboard
      with: {key: done, value: true}
    - condition: CheckBlackboard
      with: {key: done, equals: true}
