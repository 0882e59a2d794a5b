# Included by include_remap.yaml: press down under force control until the contact force
# settles, and write the surface's height as `contact_height` on this tree's own blackboard.
pegbt: 1
name: find_surface
doc: Approach the perceived hole and find the surface under force control.
params:
  push_force: "10 N"
root:
  sequence:
    - skill: ApproachHole
      with: {height: "5 mm", tolerance: "0.3 mm", angle_tolerance: "0.5 deg"}
      timeout: "4 s"
    - skill: ForceApproach
      with: {push_force: "${push_force}"}
      timeout: "3 s"
