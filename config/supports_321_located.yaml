# The 3-2-1 locating scheme of Section 3.2 (Fig. 9), Stage 2: the part rests on the stop.
# In the paper's frame of Fig. 9 (the part slides along Y toward the stop), SI units (m, N, N m),
# with b = 0.02, c = 0.01, d = 0.03 and v = c + d = 0.04. Expected: rank 6, det = -2 b d^2
# = -3.6e-05, and all six reactions positive under a clamping force with components toward
# the guide, the wall and the stop (the paper's direction 7; its Fig. 9 is lost).
# Run: adaptive-gripper supports config/supports_321_located.yaml
description: 3-2-1 scheme, Stage 2 (located on the stop)
supports:
  - {name: guide 1, point: [-0.02, 0.01, 0.0], direction: [0, 0, 1]}
  - {name: guide 2, point: [-0.02, 0.04, 0.0], direction: [0, 0, 1]}
  - {name: guide 3, point: [0.02, 0.04, 0.0], direction: [0, 0, 1]}
  - {name: wall 4, point: [-0.03, 0.01, 0.0], direction: [1, 0, 0]}
  - {name: wall 5, point: [-0.03, 0.04, 0.0], direction: [1, 0, 0]}
  - {name: stop 6, point: [0.0, 0.0, 0.0], direction: [0, 1, 0]}
# 10 N along each of -X, -Y, -Z applied at p = (-0.008, 0.03, 0.005): M = p x F.
wrench: [-10.0, -10.0, -10.0, -0.25, -0.13, 0.38]
