# 4. A guard and timeouts: the guard is checked on every tick of the node it sits on, and
#    fails it (and the episode) the moment its condition turns false; a timeout fails a node
#    still running after that much simulated time. The shipped trees all look like this.
pegbt: 1
name: guard_timeout
doc: The first insertion under a wrist-force guard, every stage bounded in time.
cell: round_hole
params:
  force_limit: "50 N"
root:
  sequence:
    - skill: ApproachHole
      with: {height: "5 mm", tolerance: "0.3 mm", angle_tolerance: "0.5 deg"}
      timeout: "4 s"
    - skill: Touch
      with: {speed: "10 mm/s", contact_force: "3 N", max_travel: "20 mm"}
      timeout: "3 s"
    - skill: SpiralSearch
      with: {push_force: "10 N", search_pitch: "0.6 mm", search_speed: "5 mm/s", search_radius: "7 mm", drop: "1 mm"}
      timeout: "15 s"
    - skill: Insert
      with: {push_force: "10 N", depth: "39 mm"}
      timeout: "5 s"
  guard:                      # on the root: the whole episode stops on a hard contact
    condition: ForceBelow
    with: {max_force: "${force_limit}"}
  name: insertion             # the root's path is /insertion, its guard's /insertion@guard
