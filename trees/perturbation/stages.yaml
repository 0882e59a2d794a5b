pegbt: 1
name: stages
doc: The four stages of paper 001 (Fig. 6, eq. 23-26), each skipped when the situation does not need it.
params:
  push_force: "10 N"
  contact_force: "3 N"
  caught_depth: "0.3 mm"
  past_depth: "1.5 mm"
  max_tilt: "2 deg"
  search_time: "6 s"
  align_time: "3 s"
  sweep: "40 deg"
  insert_time: "5 s"
  rub_torque: "0.3 N m"  # 001 eq. 20 f_rub
  depth: "26 mm"         # along the perceived axis: 1 mm past the keyhole cell's 25 mm success depth (bore 30 mm)
root:
  sequence:
    - skill: Approaching
      with: {push_force: "${push_force}", contact_force: "${contact_force}", rest_speed: "3 mm/s"}
      timeout: "3 s"
    - fallback:
        - condition: DepthAtLeast
          with: {depth: "${caught_depth}"}
          name: in_the_bore
        - skill: Searching
          with:
            push_force: "${push_force}"
            spiral_force_variation: "3 N"   # 001 eq. 22 alpha
            spiral_force: "5 N"             # beta
            spiral_rate: "6 rad/s"          # v_spiral
            spiral_amplitude_rate: "1.5 rad/s"
            caught_depth: "${caught_depth}"
            past_depth: "${past_depth}"
            max_tilt: "${max_tilt}"
          timeout: "${search_time}"
      name: search_unless_in_the_bore
    - fallback:
        - condition: PastEntrance
          with: {past_depth: "${past_depth}", max_tilt: "${max_tilt}"}
          name: past_the_entrance
        - skill: Aligning
          with:
            push_force: "${push_force}"
            wiggle_torque: "0.06 N m"       # 001 eq. 21 f_wiggle
            wiggle_rate: "8 rad/s"          # v_wiggle
            rub_torque: "${rub_torque}"     # 001 eq. 20 f_rub
            rub_rate: "3 rad/s"             # v_rub
            past_depth: "${past_depth}"
            max_tilt: "${max_tilt}"
          timeout: "${align_time}"
        - skill: TurnToKey
          with:
            push_force: "${push_force}"
            sweep: "${sweep}"
            turn_rate: "30 deg/s"
            catch_torque: "0.12 N m"
            past_depth: "${past_depth}"
            max_tilt: "${max_tilt}"
          timeout: "6 s"
      name: align_unless_past_the_entrance
    - skill: Insert                     # 001 eq. 26, "inserting"
      name: Inserting
      with: {push_force: "${push_force}", depth: "${depth}"}
      timeout: "${insert_time}"
