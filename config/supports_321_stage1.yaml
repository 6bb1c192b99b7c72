# The 3-2-1 locating scheme of Section 3.2 (Fig. 9), Stage 1: the stop is not reached yet.
# Same supports as supports_321_located.yaml without the stop 6 (paper's frame, SI units).
# Expected: rank 5, one free motion [0, 1, 0, 0, 0, 0] (the part slides along Y), and no
# equilibrium under the clamping force: it pushes the part toward the stop.
description: 3-2-1 scheme, Stage 1 (sliding toward the stop)
supports:
  - {name: guide 1, point: [-0.02, 0.01, 0.0], direction: [0, 0, 1]}
  - {name: guide 2, point: [-0.02, 0.04, 0.0], direction: [0, 0, 1]}
  - {name: guide 3, point: [0.02, 0.04, 0.0], direction: [0, 0, 1]}
  - {name: wall 4, point: [-0.03, 0.01, 0.0], direction: [1, 0, 0]}
  - {name: wall 5, point: [-0.03, 0.04, 0.0], direction: [1, 0, 0]}
wrench: [-10.0, -10.0, -10.0, -0.25, -0.13, 0.38]
