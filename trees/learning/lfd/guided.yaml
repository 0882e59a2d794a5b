pegbt: 1
name: lfd_guided
doc: >-
  The robot's side of a demonstration by hand: it commands nothing while the teacher guides the
  peg (`pegbt demo record teacher`, trees/learning/lfd/demonstrate.py) and the recorder samples it.
cell: cranfield
root:
  skill: Wait
  with: {duration: "50 s"}   # below the cell's 60 s limit; the teacher ends the episode when done
