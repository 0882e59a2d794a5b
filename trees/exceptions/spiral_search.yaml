pegbt: 1
name: spiral_search
doc: >-
  Blind Archimedean spiral around the perceived hole under the hybrid force law of 003 (the
  conventional search of 000 and 004's references), pitch below the capture range, until the
  peg drops into the hole (left there for an insertion) or the spiral passes its radius.
params:
  push_force: "10 N"
  force_damping: "200 N s/m"
  search_pitch: "0.8 mm"        # below the capture range of a chamfered peg in a 0.3 mm clearance hole
  search_speed: "10 mm/s"
  search_radius: "7.5 mm"
  drop: "1 mm"
root:
  sequence:
    - skill: ForceApproach
      with: {push_force: "${push_force}", force_damping: "${force_damping}"}
      timeout: "3 s"
    - skill: SpiralSearch
      with:
        push_force: "${push_force}"
        force_damping: "${force_damping}"
        search_pitch: "${search_pitch}"
        search_speed: "${search_speed}"
        search_radius: "${search_radius}"
        drop: "${drop}"
