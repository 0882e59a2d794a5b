pegbt: 1
name: vision_adjust_insertion
doc: >-
  002's framework (Fig. 1): locate the hole in the camera's RGB-D frame, approach it, press and
  adjust the peg from the contact wrench with the broad learning system until it is in, push it
  home; a spiral search (exceptions/) when the adjustments give up.
cell: ../sim/cells/large_hole.yaml
params:
  diameter_range: ["30 mm", "46 mm"]  # the hole sizes LocateHole looks for (38 mm here; 15-25 mm for large_hole_small)
  learn: false                  # true: each success adds its corrected samples to the model (002 eq. 8-10)
  depth: "39 mm"                # 1 mm past the cell's 38 mm success depth (bore 40 mm)
  force_limit: "80 N"
root:
  sequence:
    - skill: MoveBy                 # out of the fixed camera's line of sight to the hole
      with: {offset: ["0 mm", "80 mm", "60 mm"], tolerance: "2 mm", angle_tolerance: "2 deg", max_speed: "100 mm/s"}
      timeout: "3 s"
    - skill: LocateHole             # 002 sec. 2: detection, Hough circle, PCA of local normals
      with: {diameter_range: "${diameter_range}"}
    - skill: ApproachHole           # above the located hole, along its normal
      with: {height: "8 mm", tolerance: "0.3 mm", angle_tolerance: "0.5 deg", max_speed: "100 mm/s"}
      timeout: "4 s"
    - fallback:
        - skill: AdjustByContact    # 002 sec. 3: press, predict delta from the wrench, move, again
          with: {learn: "${learn}"}
        - include: exceptions/spiral_search.yaml
          with: {search_pitch: "1.5 mm", search_radius: "8 mm", drop: "3 mm"}
      name: adjust
    - skill: Insert
      with:
        push_force: "10 N"
        depth: "${depth}"
        stiffness: ["200 N/m", "200 N/m", 0, "2 N m/rad", "2 N m/rad", "2 N m/rad"]
        damping: ["400 N s/m", "400 N s/m", "400 N s/m", "0.1 N m s/rad", "0.1 N m s/rad", "0.1 N m s/rad"]
      timeout: "6 s"
  guard:
    condition: ForceBelow
    with: {max_force: "${force_limit}"}
  name: vision_adjust
