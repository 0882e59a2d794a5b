pegbt: 1
name: fallback_all_fail
doc: "A fallback whose children all fail fails."
root:
  fallback:
    - skill: Fail
    - skill: Fail
