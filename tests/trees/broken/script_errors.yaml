# expect: 14:45: Script: code: unknown unit 'sec' in '3 sec' (did you mean 's'?)
# expect: 16:29: Script: code: expected a value, got '*'
# expect: 21:20: Script: code: expected a value, got the end of the code
# expect: 23:29: ScriptCondition: code: '=' assigns: a condition only compares (did you mean '=='?)
# expect: 24:7: reads blackboard key 'speed'
pegbt: 1
name: script_errors
blackboard: {attempts: 0, done: false}
root:
  # positions point into the code: a flow string's column counts from its opening quote, a
  # literal block's lines are the file's own
  sequence:
    - skill: Script
      with: {code: "attempts += 1; done = 3 sec"}
    - skill: Script
      with: {code: 'x := 1 +* 2'}
    - skill: Script
      with:
        code: |
          x := 1;
          y := (2 +
    - condition: ScriptCondition
      with: {code: attempts = 3}
    - condition: ScriptCondition
      with: {code: "speed > 5 mm/s"}
