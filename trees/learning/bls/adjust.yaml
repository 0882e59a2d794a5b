pegbt: 1
name: bls_adjust
doc: >-
  002's adjustment experiment (sec. 4.2, Tables 1-3): start at a pose (OA, OB, alpha) above the
  hole, press and adjust from the contact wrench until the peg is in, then push it home.
params:
  oa: "4 mm"
  ob: "20 mm"
  alpha: "0 deg"
  learn: false
  depth: "39 mm"
root:
  sequence:
    - skill: AdjustmentStart
      with: {oa: "${oa}", ob: "${ob}", alpha: "${alpha}", tolerance: "0.2 mm", angle_tolerance: "0.3 deg"}
      timeout: "3 s"
    - skill: AdjustByContact
      with: {learn: "${learn}"}
    - skill: Insert
      with:
        push_force: "10 N"
        depth: "${depth}"
        stiffness: ["200 N/m", "200 N/m", 0, "2 N m/rad", "2 N m/rad", "2 N m/rad"]
        damping: ["400 N s/m", "400 N s/m", "400 N s/m", "0.1 N m s/rad", "0.1 N m s/rad", "0.1 N m s/rad"]
      timeout: "6 s"
