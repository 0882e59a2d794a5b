# 5. An include with remap: an included file is a subtree with its own params and its own
#    blackboard. `remap` names which of this tree's entries its keys are: the surface the
#    subtree finds (its `contact_height`) becomes `surface` here, and the search below reads
#    `surface` as its `contact_height` through a composite's remap.
pegbt: 1
name: include_remap
doc: Find the surface in an included subtree, then search and insert from the height it found.
cell: round_hole
root:
  sequence:
    - include: parts/find_surface.yaml
      with: {push_force: "8 N"}
      remap: {contact_height: surface}
    - sequence:
        - skill: StochasticSearch
          with: {push_force: "8 N", diameter: "12 mm", max_time: "15 s"}
        - skill: Insert
          with: {push_force: "10 N", depth: "39 mm"}
      remap: {contact_height: surface}
      name: from_the_surface
