pegbt: 1
name: stages
doc: The four stages of paper 001 (Fig. 6, eq. 23-26), each skipped when the situation does not need it.
params:
  f_push: "10 N"
  contact_force: "3 N"
  caught_depth: "0.3 mm"
  past_depth: "1.5 mm"
  max_tilt: "2 deg"
  search_time: "6 s"
  align_time: "3 s"
  sweep: "40 deg"
  insert_time: "5 s"
root:
  sequence:
    - skill: Approaching
      with: {f_push: "${f_push}", contact_force: "${contact_force}", rest_speed: "3 mm/s"}
      timeout: "3 s"
    - fallback:
        - condition: DepthAtLeast
          with: {depth: "${caught_depth}"}
          name: in_the_bore
        - skill: Searching
          with:
            f_push: "${f_push}"
            alpha: "3 N"
            beta: "5 N"
            v_spiral: "6 rad/s"
            v_amplitude: "1.5 rad/s"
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
            f_push: "${f_push}"
            f_wiggle: "0.06 N m"
            v_wiggle: "8 rad/s"
            f_rub: "0.3 N m"
            v_rub: "3 rad/s"
            past_depth: "${past_depth}"
            max_tilt: "${max_tilt}"
          timeout: "${align_time}"
        - skill: TurnToKey
          with:
            f_push: "${f_push}"
            sweep: "${sweep}"
            rate: "30 deg/s"
            catch_torque: "0.12 N m"
            past_depth: "${past_depth}"
            max_tilt: "${max_tilt}"
          timeout: "6 s"
      name: align_unless_past_the_entrance
    - skill: Inserting
      with: {f_push: "${f_push}"}
      timeout: "${insert_time}"
