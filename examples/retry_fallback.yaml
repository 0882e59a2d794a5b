# 3. Adding a retry and a fallback search to the first insertion: `Touch` gets a second try,
#    and when the spiral gives up, 003's stochastic search (an include of a shipped subtree,
#    `pegbt:` names pegbt's own trees folder) looks again before the insertion.
pegbt: 1
name: retry_fallback
doc: The first insertion, with a retried touch and a stochastic search behind the spiral.
cell: round_hole
params:
  push: "10 N"                # one value, used by three leaves: `--param push=12N` changes them all
root:
  sequence:
    - skill: ApproachHole
      with: {height: "5 mm", tolerance: "0.3 mm", angle_tolerance: "0.5 deg"}
    - skill: Touch
      with: {speed: "10 mm/s", contact_force: "3 N", max_travel: "20 mm"}
      retry: 2                # a failed touch (no surface within 20 mm) is tried once more
    - fallback:               # the first child that succeeds wins
        - skill: SpiralSearch
          with: {push_force: "${push}", search_pitch: "0.6 mm", search_speed: "5 mm/s", search_radius: "4 mm", drop: "1 mm"}
          timeout: "4 s"      # a spiral that found nothing in 4 s has failed
        - include: pegbt:exceptions/stochastic_search.yaml
          with: {push_force: "${push}", max_time: "10 s"}
      name: search
    - skill: Insert
      with: {push_force: "${push}", depth: "39 mm"}
