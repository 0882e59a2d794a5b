# expect: 7:15: unknown unit 'sec' in '3 sec' (did you mean 's'?)
pegbt: 1
name: units
root:
  skill: Wait
  with:
    duration: 3 sec
