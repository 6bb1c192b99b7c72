# The Table I family with TPE on the mean location time, tuned on turned placements too: as
# table1_tpe.yaml, at a = 30 and 35 mm with the part turned by -0.04, 0 and +0.04 rad (48 grasps
# a trial). The held-out draws turn the part by up to 0.05 rad, and most grasps that fail there
# fail through the turn (the best of table1_tpe.yaml, tuned at no turn, lost 7 of 48 held out);
# tuning on turned placements asks for a design that locates them too. Trial 0 is the shipped
# design. About 20 minutes for 40 trials on two cores.
# Run: adaptive-gripper optimize config/optimize/table1_turned.yaml --out runs/table1_turned
#      (docs/sim/optimize.md)
description: adaptive gripper, Table I family turned, TPE (drive, gear, springs, crank)
design: adaptive
config: ''
seed: 0
trials: 40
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
placements: {offsets: [0.03, 0.035], yaws: [-0.04, 0.0, 0.04]}
held_out:
  draws: 6
  offset: {low: 0.025, high: 0.04}
  yaw: {low: -0.05, high: 0.05}
  seed: 7
objectives: [mean_time]
envelope: {offsets: [0.03, 0.035, 0.04, 0.045, 0.05], yaws: [0.0]}
table1: {parts: [T1, T2, C, P], offset: 0.03}
