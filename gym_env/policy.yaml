pegbt: 1
name: policy
doc: >-
  The tree of a pegbt.gym environment without tree=: the policy commands the arm itself, so this
  tree only runs on, under the force guard the shipped trees use, which ends the episode on a
  hard contact; the cell's time limit ends it otherwise.
params:
  max_force: "50 N"
root:
  skill: Succeed
  name: policy
  keep_running_until_failure: true
  guard:
    condition: ForceBelow
    with: {max_force: "${max_force}"}
