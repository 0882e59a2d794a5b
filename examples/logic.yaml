pegbt: 1
name: logic_demo
doc: A logic-only tree for the clock cell - waits, a fallback with a timeout, a blackboard check.
params:
  pause: "0.5 s"
root:
  sequence:
    - skill: Wait
      with: {duration: "${pause}"}
    - fallback:
        - skill: Wait
          with: {duration: "2 s"}
          timeout: "1 s"
        - include: parts/recover.yaml
          with: {pause: "0.2 s"}
          remap: {done: done}   # the included tree has its own blackboard: `done` crosses back
      name: wait_or_recover
    - condition: CheckBlackboard
      with: {key: done, equals: true}
