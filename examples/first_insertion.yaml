# 2. A first insertion on a MuJoCo cell: four stages in a sequence, each a leaf of the
#    registry (`pegbt skills NAME` shows its parameters). Every value carries its unit.
pegbt: 1
name: first_insertion
doc: Approach the perceived hole, touch the surface, spiral until the peg drops in, push it home.
cell: round_hole              # a shipped cell by name; `pegbt run --cell ...` picks another
root:
  sequence:
    - skill: ApproachHole     # above the hole the camera saw (1-3 mm off on this cell)
      with: {height: "5 mm", tolerance: "0.3 mm", angle_tolerance: "0.5 deg"}
    - skill: Touch            # down until the wrist feels 3 N: the plate's surface
      with: {speed: "10 mm/s", contact_force: "3 N", max_travel: "20 mm"}
    - skill: SpiralSearch     # press and spiral out until the tip drops 1 mm: the hole
      with: {push_force: "10 N", search_pitch: "0.6 mm", search_speed: "5 mm/s", search_radius: "7 mm", drop: "1 mm"}
    - skill: Insert           # push along the hole axis, compliant sideways and in tilt
      with: {push_force: "10 N", depth: "39 mm"}
