# expect: 7:3: duplicate key 'with' (first at line 6)
pegbt: 1
name: dup
root:
  skill: Wait
  with: {duration: 1}
  with: {duration: 2}
