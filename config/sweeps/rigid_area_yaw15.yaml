# The rigid jaw with parts turned by psi = 15 deg at the start, l = 35 mm, R = 2..7 mm
# (102 grasps; docs/sim/rigid_area.md, "A turned part").
description: rigid-jaw adaptivity area, turned parts
design: rigid
config: ''
parts:
  - {shape: cylinder, radius: 0.01, length: 0.035}
schemes: [basic]
yaws: [0.2617993877991494]     # rad, 15 deg
parameters:
  part.radius: {first: 0.002, last: 0.007, step: 0.001}   # m
  offset: {first: 0.0, last: 0.08, step: 0.005}           # m
plot: {x: part.radius, y: offset, metric: success}
