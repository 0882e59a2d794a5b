pegbt: 1
name: include_twice
doc: "The same file included twice with the same params shares one BehaviorTree."
root:
  sequence:
    - include: parts/pause.yaml
    - include: parts/pause.yaml
