pegbt: 1
name: round_hole_insertion
doc: Approach the perceived hole, touch the surface, spiral until the peg drops in, push it home.
cell: ../sim/cells/round_hole.yaml
params:
  force_limit: "50 N"
  push: "10 N"
  search_radius: "7 mm"
  depth: "39 mm"   # along the perceived axis: 1 mm past the cell's 38 mm success depth (bore 40 mm), room for perception's tilt
root:
  sequence:
    - skill: ApproachHole
      with: {height: "5 mm", tolerance: "0.3 mm", angle_tolerance: "0.5 deg"}
      timeout: "4 s"
    - skill: Touch
      with: {speed: "10 mm/s", contact_force: "3 N", max_travel: "20 mm"}
      timeout: "3 s"
    - skill: SpiralSearch
      with: {push_force: "${push}", search_pitch: "0.6 mm", search_speed: "5 mm/s", search_radius: "${search_radius}", drop: "1 mm"}
    - skill: Insert
      with:
        push_force: "${push}"
        depth: "${depth}"
        stiffness: ["200 N/m", "200 N/m", 0, "2 N m/rad", "2 N m/rad", "2 N m/rad"]
        damping: ["400 N s/m", "400 N s/m", "400 N s/m", "0.1 N m s/rad", "0.1 N m s/rad", "0.1 N m s/rad"]
      timeout: "5 s"
  guard:
    condition: ForceBelow
    with: {max_force: "${force_limit}"}
  name: insertion
