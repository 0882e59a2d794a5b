# expect: 7:1: YAML syntax error: expected ',' or ']', but got '<stream end>' (while parsing a flow sequence at 6:14)
pegbt: 1
name: broken
root:
  sequence:
    - skill: [Wait
