# expect: 7:14: tree 'recover' has no param 'paus' (did you mean 'pause'?)
pegbt: 1
name: include_params
root:
  sequence:
    - include: parts/recover.yaml
      with: {paus: "1 s"}
