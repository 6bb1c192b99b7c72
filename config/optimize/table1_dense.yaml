# table1_held.yaml tuned on three gaps instead of two: a = 30, 32.5 and 35 mm square to S
# (24 grasps a trial), 64 trials. The shipped design stalls P with joint B locked at 32.5 mm
# (bench/turn_envelope.py), so it is not feasible here: the study asks whether any design within
# the bounds locates every grasp between the gaps where the shipped one does. The held-out set
# is drawn by the same rule as table1_held.yaml's (a = 30-35 mm, psi = 0) from another seed,
# fixed before the study ran; the turned draws are again the robustness set.
# Run: nice -n 10 adaptive-gripper optimize config/optimize/table1_dense.yaml
#        --out runs/table1_dense --workers 2   (docs/sim/optimize.md)
description: adaptive gripper, Table I family, TPE, tuned on three gaps
design: adaptive
config: ''
seed: 0
trials: 64
batch: 8
sampler: tpe
start_from_shipped: true
variables:
  drive.voltage: {low: 12.0, high: 18.0}                         # V (shipped 12)
  motor.gear_ratio: {low: 700.0, high: 900.0}                    # (shipped 750)
  sim.linkage.springs.joint_b.stiffness: {low: 0.4, high: 1.0}   # N m/rad (shipped 0.5)
  sim.linkage.springs.joint_f.stiffness: {low: 0.5, high: 2.0}   # N m/rad (shipped 1.0)
  linkage.crank_scale: {low: 0.9, high: 1.1}                     # x |OE| = 97.9 mm (shipped 1)
fixed:
  grasp.timeout: 3.0
family: [T1, T2, C, P]
schemes: [basic, joint_b_fixed]
placements: {offsets: [0.03, 0.0325, 0.035], yaws: [0.0]}
held_out:
  draws: 8
  offset: {low: 0.03, high: 0.035}
  yaw: {low: 0.0, high: 0.0}
  seed: 8
robustness:
  draws: 6
  offset: {low: 0.025, high: 0.04}
  yaw: {low: -0.05, high: 0.05}
  seed: 7
objectives: [mean_time]
envelope: {offsets: [0.03, 0.035, 0.04, 0.045, 0.05], yaws: [0.0]}
table1: {parts: [T1, T2, C, P], offset: 0.03}
