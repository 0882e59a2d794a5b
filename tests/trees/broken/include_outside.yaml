# expect: 6:16: include '../../../core/units.py' is outside the folders
pegbt: 1
name: include_outside
root:
  sequence:
    - include: ../../../core/units.py
