pegbt: 1
name: include_params
doc: "The same file with other params is another BehaviorTree."
root:
  sequence:
    - include: parts/pause.yaml
      with: {pause: "0.1 s"}
    - include: parts/pause.yaml
      with: {pause: "0.2 s"}
