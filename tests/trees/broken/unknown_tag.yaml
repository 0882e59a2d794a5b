# expect: 5:9: unknown YAML tag '!foo'
pegbt: 1
name: unknown_tag
root:
  with: !foo {duration: 1}
  skill: Wait
