# A small piece of the rigid-area grid (16 grasps; a 1.5 s time limit keeps the creeping jams
# short: about 5 s of CPU on one core): for tests and for trying the sweep engines
# (adaptive-gripper sweep config/sweeps/rigid_area_small.yaml --out FILE.csv).
description: rigid-jaw adaptivity area, a small grid
design: rigid
config: ''
parts:
  - {shape: cylinder, radius: 0.01, length: 0.038}
schemes: [basic]
yaws: [0.0]
parameters:
  part.radius: [0.006, 0.009, 0.012, 0.015]               # m
  offset: {first: 0.0, last: 0.06, step: 0.02}            # m, a
  grasp.timeout: [1.5]                                    # s
plot: {x: part.radius, y: offset, metric: success}
