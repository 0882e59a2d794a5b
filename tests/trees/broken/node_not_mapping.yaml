# expect: 6:7: expected a node (a mapping with one of sequence
pegbt: 1
name: not_a_node
root:
  sequence:
    - Wait
