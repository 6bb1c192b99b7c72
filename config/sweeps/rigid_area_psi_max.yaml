# The rigid jaw with parts turned at the start by psi_max of the area's left edge: l = 35 mm,
# R_min(35 mm) = 10.48 mm from eq. (10), psi_max = arctan(2 R_min / l) - arctan(f3) = 19.60 deg.
# A part of R < R_min turned so far lies beyond its own psi_max (it can wedge on its diagonal
# between walls 8 and 9); a part of R >= R_min turned so far does not fit between the walls
# (its turned extent l cos psi + 2 R sin psi exceeds 2 b = 40 mm), so R stops at 10 mm.
# 153 grasps (docs/sim/rigid_area.md, "A turned part").
description: rigid-jaw adaptivity area, parts turned by psi_max at the left edge
design: rigid
config: ''
parts:
  - {shape: cylinder, radius: 0.01, length: 0.035}
schemes: [basic]
yaws: [0.3420218015686113]     # rad, 19.60 deg
parameters:
  part.radius: {first: 0.002, last: 0.010, step: 0.001}   # m
  offset: {first: 0.0, last: 0.08, step: 0.005}           # m
  grasp.timeout: [3.0]                                    # s, as rigid_area.yaml
plot: {x: part.radius, y: offset, metric: success}
