# The tree of the zigzag_search package: it names `ZigZagSearch`, which only an installed
# pegbt-zigzag-search provides (`pegbt validate` without it: "no skill or condition named ...").
pegbt: 1
name: zigzag_insertion
doc: Find the surface, sweep for the hole in a zig-zag, insert.
cell: round_hole
root:
  sequence:
    - skill: ApproachHole
      with: {height: "5 mm", tolerance: "0.3 mm", angle_tolerance: "0.5 deg"}
      timeout: "4 s"
    - skill: ForceApproach    # writes the surface's height as `contact_height`
      with: {push_force: "10 N"}
      timeout: "3 s"
    - skill: ZigZagSearch
      with: {push_force: "10 N", half_width: "4 mm", pitch: "1 mm", speed: "10 mm/s"}
      timeout: "20 s"
    - skill: Insert
      with: {push_force: "10 N", depth: "39 mm"}
