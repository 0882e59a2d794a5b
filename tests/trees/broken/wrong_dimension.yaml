# expect: 7:24: Wait: duration: '10 N' is a force, expected a time like '250 ms'
pegbt: 1
name: dims
root:
  sequence:
    - skill: Wait
      with: {duration: "10 N"}
