# The Table I family with TPE on the mean location time alone (a failed grasp counts as the time
# limit, and the constraints steer toward designs that locate every grasp): the drive faster than
# the shipped one only (12-18 V), the gear ratio 700-900 (the torque that keeps a grasp from
# stalling), the springs at B and F, the crank +-10 %. The runs of table1.yaml found the shipped
# 12 V / 750 the fastest feasible design and most faster ones stalling C or P; here the
# optimiser spends its trials where a faster design can be. Trial 0 is the shipped design.
# Run: adaptive-gripper optimize config/optimize/table1_tpe.yaml --out runs/table1_tpe
#      (docs/sim/optimize.md)
description: adaptive gripper, Table I family, TPE (drive, gear, springs, crank)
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
placements: {offsets: [0.03, 0.035], yaws: [0.0]}
held_out:
  draws: 6
  offset: {low: 0.025, high: 0.04}
  yaw: {low: -0.05, high: 0.05}
  seed: 7
objectives: [mean_time]
envelope: {offsets: [0.03, 0.035, 0.04, 0.045, 0.05], yaws: [0.0]}
table1: {parts: [T1, T2, C, P], offset: 0.03}
