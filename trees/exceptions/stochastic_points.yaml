pegbt: 1
name: stochastic_points
doc: >-
  pegbt's variant of 003's stochastic search: moves to random points drawn uniformly within the
  15 mm circle around the perceived hole, instead of 003's random increments (eq. 18), so the
  search never leaves the circle.
params:
  push_force: "10 N"
root:
  sequence:  # one child: a file's root may not itself be an include
    - include: stochastic_search.yaml
      with: {push_force: "${push_force}", walk: points}
