# expect: parts/bad_part.yaml:6:14: unknown skill 'Sucess' (did you mean 'Succeed'?)
# expect: 8:14: unknown skill 'Fial' (did you mean 'Fail'?)
pegbt: 1
name: include_errors
root:
  sequence:
    - include: parts/bad_part.yaml
    - skill: Fial
