pegbt: 1
name: lock_insertion
doc: Six-state insertion of a key into a lock base inclined up to 35 deg (paper 004, Fig. 4, Tables 3-4).
cell: ../sim/cells/inclined_lock.yaml
params:
  force_limit: "50 N"
  model: contact_state_1dcnn_gru.npz  # the shipped 1DCNN-GRU; a path to your own model works too
  align_time: "6 s"                  # Align gives up and backs off after this (the spiral then covers 3.9 mm)
  depth: "24 mm"                     # C5, along the perceived hole axis: 2 mm past the cell's 22 mm success
                                     # depth, room for perception's error along an axis inclined 35 deg (bore 26 mm)
  max_tilt: "40 deg"                 # runaway tilt: Align fails, and its back-off turns the peg upright, when
                                     # the peg is further than this from vertical (the lock: up to 35 deg, 004
  max_axis_tilt: "50 deg"            # sec. 4) or than this from the perceived hole axis (S1 starts it up to
                                     # 35 deg off; 40 deg tripped on transients of case 2, seeds 0-99: 92 %)
  key_yaw_gain: "2 Hz"               # the key tab kept on the perceived slot (the slot leaves about 1.3 deg)
  success_depth: "22 mm"             # what the final check asks, as the inclined_lock cell's task does
  tdx: [-0.5, -0.5, -0.1, 0.1, 0.5, 0.5, 0.5, 0.5, 0.1, -0.1, -0.5, -0.5]   # 004 Table 4 t_dx per class, N m
  tdy: [-0.1, -0.5, -0.5, -0.5, -0.5, -0.1, 0.1, 0.5, 0.5, 0.5, 0.5, 0.1]   # 004 Table 4 t_dy per class, N m
root:
  sequence:
    - skill: ApproachHole                 # S1: position control above the perceived hole (C1)
      name: S1_Approach
      with: {orientation: vertical, height: "8 mm", tolerance: "0.3 mm", angle_tolerance: "0.5 deg"}
      timeout: "3 s"
    - sequence:                           # contact lost in S3-S5 -> back to Contact
        - skill: Contact                  # S2 (C2: steady contact force)
          name: S2_Contact
          with:
            inertia: [50, 50, 80, 0.5, 0.5, 0.5]
            damping: [1000, 1000, 1000, 10, 10, 10]
            wrench: ["0 N", "0 N", "10 N", "0 N m", "0 N m", "0 N m"]
            force_tolerance: "1.5 N"
            settle: "0.1 s"
            key_yaw_gain: "${key_yaw_gain}"
          timeout: "4 s"
        - fallback:                       # C5 already holds: a retry's Contact let the peg run down the bore
            - condition: DepthAtLeast
              name: C5_reached
              with: {depth: "${depth}"}
            - sequence:
                - fallback:                       # Align not converging in time -> back off, retry
                    - skill: Align                # S3 (C3: the tip drops into the bore)
                      name: S3_Align
                      with:
                        inertia: [50, 50, 50, 0.08, 0.08, 0.5]
                        damping: [1000, 1000, 1000, 1.6, 1.6, 10]
                        wrench: ["0 N", "0 N", "10 N", "0 N m", "0 N m", "0 N m"]
                        model: "${model}"
                        tdx: "${tdx}"
                        tdy: "${tdy}"
                        drop_to_fit: "2 mm"
                        slide_speed: "2 mm/s"             # C3 counts no drop while the tip slides down the plate
                        max_drop_tilt: "20 deg"           # nor while the peg is this far off the perceived axis
                        search_pitch: "1 mm"
                        search_speed: "8 mm/s"
                        search_radius: "4 mm"             # 3.9 mm reached in 6 s; later tries starting 3.5 mm out
                                                          # (retry_radius) lost more to the time limit than they found
                        centring_gain: "2 Hz"                # the spiral stays around the perceived hole position
                        max_tilt: "${max_tilt}"
                        max_axis_tilt: "${max_axis_tilt}"
                        key_yaw_gain: "${key_yaw_gain}"
                      timeout: "${align_time}"
                    - sequence:
                        - skill: BackOff
                          with: {distance: "3 mm", speed: "10 mm/s", upright_after_runaway: true}
                          timeout: "2 s"                  # turning 40 deg back upright at 5 Hz takes about 0.75 s
                        - skill: Fail
                          with: {reason: "Align did not converge: backed off to retry"}
                      name: back_off
                  name: align
                  retry: 3
                - skill: Fit                      # S4 (C4: deeper in)
                  name: S4_Fit
                  with:
                    inertia: [50, 50, 50, 0.1, 0.1, 0.5]
                    damping: [1000, 1000, 1000, 2, 2, 10]
                    wrench: ["0 N", "0 N", "12 N", "0 N m", "0 N m", "0 N m"]
                    model: "${model}"
                    tdx: "${tdx}"
                    tdy: "${tdy}"
                    drop_to_insert: "7 mm"
                    key_yaw_gain: "${key_yaw_gain}"
                  timeout: "4 s"
                - skill: Insertion                # S5 (C5: insertion depth reached)
                  name: S5_Insertion
                  with:
                    inertia: [50, 50, 50, 0.5, 0.5, 0.5]
                    damping: [1000, 1000, 1000, 10, 10, 10]
                    wrench: ["0 N", "0 N", "20 N", "0 N m", "0 N m", "0 N m"]
                    model: "${model}"
                    tdx: "${tdx}"
                    tdy: "${tdy}"
                    depth: "${depth}"
                    key_yaw_gain: "${key_yaw_gain}"
                  timeout: "5 s"
              name: align_to_insertion
          name: to_depth
      name: contact_to_insertion
      retry: 3
    - skill: Complete                     # S6: F_d = 0, at rest in the bore
      name: S6_Complete
      with:
        inertia: [50, 50, 50, 0.5, 0.5, 0.5]
        damping: [1000, 1000, 1000, 10, 10, 10]
        wrench: [0, 0, 0, 0, 0, 0]
        hold: "0.2 s"
    - condition: Inserted
      with: {depth: "${success_depth}", max_tilt: "3 deg"}
  guard:
    condition: ForceBelow
    with: {max_force: "${force_limit}"}
  name: lock_insertion
