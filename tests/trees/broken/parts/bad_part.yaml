pegbt: 1
name: bad_part
root:
  sequence:
    - skill: Succeed
    - skill: Sucess
