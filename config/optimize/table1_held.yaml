# table1_tpe.yaml (the Table I family, TPE on the mean location time; drive 12-18 V, gear
# 700-900, the springs at B and F, the crank +-10 %; trial 0 the shipped design) judged on
# held-out placements drawn from the placements the shipped design handles, 128 trials.
#
# The held-out set is decided on the shipped design's measurement alone, before this study ran
# (bench/turn_envelope.py: the family under both schemes at a = 25-40 mm in 2.5 mm steps and
# psi = 0, +-0.005, ..., +-0.03 rad, 616 grasps, 549 located). Every grasp of the family is
# located at a = 30 and 35 mm with the part square (psi = 0), the tuning placements; at 32.5 mm
# P with joint B locked stalls, at 25, 27.5, 37.5 and 40 mm others do, and at 30 mm already a
# turn of 0.005 rad stalls P. So no turn and no gap outside 30-35 mm is one where the shipped
# design locates every grasp: the held-out placements are 8 seeded draws of the gap between the
# tuning gaps, square to S (the same distribution as the tuning set, none of its points).
# The turned draws of table1_tpe.yaml (a = 25-40 mm, psi +-0.05 rad) lie beyond that envelope:
# they are kept as the robustness set, where both designs are compared and nothing is required.
# Run: nice -n 10 adaptive-gripper optimize config/optimize/table1_held.yaml
#        --out docs/sim/optimize_table1 --workers 2   (docs/sim/optimize.md)
description: adaptive gripper, Table I family, TPE, held out within the shipped envelope
design: adaptive
config: ''
seed: 0
trials: 128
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
placements: {offsets: [0.03, 0.035], yaws: [0.0]}
held_out:
  draws: 8
  offset: {low: 0.03, high: 0.035}
  yaw: {low: 0.0, high: 0.0}
  seed: 7
robustness:
  draws: 6
  offset: {low: 0.025, high: 0.04}
  yaw: {low: -0.05, high: 0.05}
  seed: 7
objectives: [mean_time]
envelope: {offsets: [0.03, 0.035, 0.04, 0.045, 0.05], yaws: [0.0]}
table1: {parts: [T1, T2, C, P], offset: 0.03}
