pegbt: 1
name: stochastic_search
doc: >-
  Stochastic search of 003 (section 4, eq. 18-23, Fig. 5): straight moves by random increments
  drawn within a circle (walk: increments, 003's) or to random points within that circle around
  the perceived hole (walk: points, pegbt's variant), while the hybrid law keeps a constant
  contact force, until the peg drops into the hole (left there for an insertion) or the time
  bound passes.
params:
  push_force: "10 N"
  force_damping: "200 N s/m"
  diameter: "15 mm"      # 003: 1.5 cm
  speed: "20 mm/s"
  drop: "1 mm"
  walk: increments    # 003 eq. 18; points: pegbt's uniform points in the circle (stochastic_points.yaml)
  max_time: "25 s"    # pegbt's bound; 003's 25 s is the MEAN extra time its exception strategies took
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
        walk: "${walk}"
        max_time: "${max_time}"
        seed: "${seed}"
