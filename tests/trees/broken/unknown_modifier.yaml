# expect: 7:7: unknown key 'timout' (did you mean 'timeout'?)
pegbt: 1
name: modifier
root:
  sequence:
    - skill: Succeed
      timout: "1 s"
