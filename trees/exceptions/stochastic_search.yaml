pegbt: 1
name: stochastic_search
doc: >-
  Stochastic search of 003 (section 4, eq. 18-23, Fig. 5): straight moves to random points
  within a circle around the perceived hole while the hybrid law keeps a constant contact force,
  until the peg drops into the hole (left there for an insertion) or the time bound passes.
params:
  push_force: "10 N"
  force_damping: "200 N s/m"
  diameter: "15 mm"      # 003: 1.5 cm
  speed: "20 mm/s"
  drop: "1 mm"
  max_time: "25 s"    # 003: the exception strategies took about 25 s
  seed: 0
root:
  sequence:
    - skill: ForceApproach
      with: {push_force: "${push_force}", force_damping: "${force_damping}"}
      timeout: "3 s"
    - skill: StochasticSearch
      with:
        push_force: "${push_force}"
        force_damping: "${force_damping}"
        diameter: "${diameter}"
        speed: "${speed}"
        drop: "${drop}"
        max_time: "${max_time}"
        seed: "${seed}"
