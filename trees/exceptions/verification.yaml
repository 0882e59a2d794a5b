pegbt: 1
name: verification
doc: >-
  Verification phase of 003 (section 4, Fig. 4): press onto the plate under force control, sweep
  +-d_x in x and go to the lowest z, sweep +-d_y in y and go to the lowest z; succeeds when that
  lowest point is a penetration into the hole, leaving the peg there for an insertion.
params:
  push_force: "10 N"          # F_d of the hybrid law (003 eq. 19-22)
  force_damping: "200 N s/m"
  d_x: "4 mm"
  d_y: "4 mm"
  speed: "5 mm/s"
  drop: "1 mm"           # below the surface that counts as a penetration
root:
  sequence:
    - skill: ForceApproach
      with: {push_force: "${push_force}", force_damping: "${force_damping}"}
      timeout: "3 s"
    - skill: SweepForLowest
      name: sweep_x
      with:
        axis: x
        distance: "${d_x}"
        speed: "${speed}"
        drop: "${drop}"
        push_force: "${push_force}"
        force_damping: "${force_damping}"
      timeout: "6 s"
    - skill: SweepForLowest
      name: sweep_y
      with:
        axis: y
        distance: "${d_y}"
        speed: "${speed}"
        drop: "${drop}"
        push_force: "${push_force}"
        force_damping: "${force_damping}"
      timeout: "6 s"
    - condition: PenetrationFound
      with: {drop: "${drop}"}
