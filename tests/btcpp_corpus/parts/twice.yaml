pegbt: 1
name: twice
doc: Includes pause.yaml under two parents, each named `stage`.
root:
  sequence:
    - sequence:
        - include: pause.yaml
          name: stage
      name: a
    - fallback:
        - include: pause.yaml
          name: stage
      name: b
