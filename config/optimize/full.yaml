# The full design optimisation of the adaptive gripper (the paper's closing remark: "to select
# optimal link lengths and to determine optimum motor speeds"): every link length of the
# class-IV group and the crank, the springs at B (link 9) and F (link 8's pin), the stop's
# position, the drive's voltage and gear ratio; the Table I family under both schemes at a = 30
# and 35 mm; NSGA-II on the mean location time and the envelope's width (30 to 50 mm). Every
# grasp of the family must be located: at 20 and 40 mm the shipped design itself stalls P (20 mm,
# joint B free) and loses C (40 mm, joint B locked), and no trial of 32 located all 24 grasps of
# 20, 30 and 40 mm (docs/sim/optimize.md). 16 grasps a trial plus 24 for the envelope: about an
# hour on two cores for 64 trials.
# Link 8 is given as a share of the crank |OE| (linkage.link_8_share): at 1 the loop O-E-F-Q is
# the shipped parallelogram whatever the crank; an absolute |QF| locked 12 of 32 trials.
# Run: adaptive-gripper optimize config/optimize/full.yaml --out runs/full [--scheduler ...]
description: adaptive gripper, full study (links, springs, stop, drive; Table I family)
design: adaptive
config: ''
seed: 0
trials: 64
batch: 16
sampler: nsga2
variables:
  linkage.crank_scale: {low: 0.85, high: 1.25}                   # x |OE| = 97.9 mm (shipped 1)
  linkage.link_4: {low: 0.025, high: 0.035}                      # m |EG| (shipped 30 mm)
  linkage.link_5: {low: 0.021, high: 0.029}                      # m |EF| (shipped 25 mm)
  linkage.link_6: {low: 0.021, high: 0.029}                      # m |GH| (shipped 25 mm)
  linkage.link_7: {low: 0.025, high: 0.035}                      # m |FH| (shipped 30 mm)
  linkage.link_8_share: {low: 0.98, high: 1.02}                  # |QF| / |OE| (shipped 1)
  linkage.link_9: {low: 0.030, high: 0.040}                      # m |BE| (shipped 35 mm)
  sim.linkage.springs.joint_b.stiffness: {low: 0.25, high: 1.0}  # N m/rad (shipped 0.5)
  sim.linkage.springs.joint_f.stiffness: {low: 0.5, high: 2.0}   # N m/rad (shipped 1.0)
  linkage.stop_x: {low: -0.004, high: 0.004}                     # m (shipped 0)
  drive.voltage: {low: 9.0, high: 18.0}                          # V (shipped 12)
  motor.gear_ratio: {low: 500.0, high: 1000.0}                   # (shipped 750)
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
objectives: [mean_time, envelope_width]
envelope: {offsets: [0.03, 0.035, 0.04, 0.045, 0.05], yaws: [0.0]}
table1: {parts: [T1, T2, C, P], offset: 0.03}
