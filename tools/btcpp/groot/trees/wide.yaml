pegbt: 1
name: groot_wide
doc: >-
  The Groot2 golden case with every node kind and modifier the export makes (tools/btcpp/groot):
  decorators, guard, preconditions, switches, includes remapped, shared and decorated.
blackboard: {mode: a, attempts: 0, travel: 0.0, ready: false}
root:
  sequence:
    - reactive_sequence:
        - condition: CheckBlackboard
          with: {key: mode, equals: a}
        - skill: Wait
          with: {duration: "16 ms"}
    - reactive_fallback:
        - skill: Fail
        - skill: Script
          with: {code: "ready = true"}
    - parallel:
        - skill: Script
          with: {code: "attempts += 1"}
        - skill: Wait
          with: {duration: "40 ms"}
      success_count: 1
      failure_count: -1
    - if_then_else:
        - condition: ScriptCondition
          with: {code: "attempts < 3"}
        - skill: Script
          with: {code: "travel += 0.5 mm"}
        - skill: Fail
    - while_do_else:
        - condition: ScriptCondition
          with: {code: "attempts < 1"}
        - skill: Fail
        - skill: Script
          with: {code: "attempts += 1"}
    - switch:
        key: mode
        cases: {a: {skill: Wait, with: {duration: "8 ms"}}, b: {skill: Fail}}
        default: {skill: Fail}
    - skill: Wait
      with: {duration: "24 ms"}
      timeout: "1 s"
      retry: 2
      repeat: 2
      invert: true
      force: success
      delay: "16 ms"
      run_once: true
    - skill: Script
      with: {code: "attempts += 1"}
      guard: {condition: CheckBlackboard, with: {key: mode, equals: a}}
      skip_if: {condition: ScriptCondition, with: {code: "attempts > 9"}}
      success_if: {condition: CheckBlackboard, with: {key: mode, equals: z}}
    - include: part.yaml
      remap: {done: finished}
      timeout: "2 s"
    - include: part.yaml
      with: {pause: "0.05 s"}
      share_blackboard: true
      name: shared_part
    - include: part.yaml
      name: own_part
