# expect: 2:1: missing required key 'pegbt'
name: no_version
root:
  skill: Succeed
