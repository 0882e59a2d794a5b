# expect: 9:25: ApproachHole: tolerance: 0.3 is out of range [0.001 mm, 50 mm]; 0.3 is read as 0.3 m; write "0.3 mm" if you meant millimetres
# expect: 11:24: PastEntrance: max_tilt: 25 is out of range [0 rad, 0.5 rad]; 25 is read as 25 rad; write "25 deg" if you meant degrees
# expect: 13:25: ApproachHole: tolerance: 80 mm is out of range [0.001 mm, 50 mm]
pegbt: 1
name: bare_numbers
root:
  sequence:
    - skill: ApproachHole
      with: {tolerance: 0.3}
    - condition: PastEntrance
      with: {max_tilt: 25}
    - skill: ApproachHole
      with: {tolerance: "80 mm"}
