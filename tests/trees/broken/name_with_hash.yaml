# expect: 8:48: 'name' must be a non-empty string without
# an explicit Wait#2 would share a path with the second auto-named Wait
pegbt: 1
name: name_with_hash
root:
  sequence:
    - {skill: Wait, with: {duration: 1}}
    - {skill: Wait, with: {duration: 1}, name: "Wait#2"}
