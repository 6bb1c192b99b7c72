# The best design of config/optimize/small.yaml: trial 9 (seed 0), written by adaptive-gripper optimize.
# On the tuning placements: mean_time 0.399, worst_time 0.704.
# The variables chosen (the rest is the base design, config/design/adaptive.yaml):
#   linkage.crank_scale: 1.16126270037994
#   sim.linkage.springs.joint_b.stiffness: 0.5961095216896989
#   drive.voltage: 16.0247625865781
# drive.voltage is the supply; the grasps closed at it too (the driver's close_voltage parameter).
# Held while tuning: grasp.timeout = 3
design: adaptive
jaw1:
  guide_length: 0.2
  guide_width: 0.08
  wall_height: 0.07
  stop_height: 0.05
reach:
  max_height: 0.052
  max_width: 0.07
  max_offset: 0.12
friction:
  guide: 0.25
  wall: 0.25
  stop: 0.25
  rubber: 1.0
linkage:
  points:
    O:
    - -0.031223883946443827
    - 0.16509487378613988
    Q:
    - -0.031223883946443827
    - 0.14009487378613988
    B:
    - 0.0146
    - 0.0852
    E:
    - 0.0496
    - 0.0852
    F:
    - 0.0496
    - 0.0602
    G:
    - 0.0796
    - 0.0852
    H:
    - 0.0796
    - 0.0602
  pad:
  - - 0.052
    - 0.058
  - - 0.106
    - 0.042
  bar:
  - 0.01
  - 0.008
  plate:
  - 0.004
  - 0.036
  plate_y: 0.021
  density: 7800.0
  link_6_mass: 0.02
  motor_range:
  - -0.05
  - 1.2
  springs:
    joint_b:
      stiffness: 0.5961095216896989
      damping: 0.005
      rest: 0.0
      range:
      - -0.3
      - 0.05
    joint_f:
      stiffness: 1.0
      damping: 0.005
      rest: 0.0
      range:
      - -0.9
      - 0.0
  joint_range:
  - -1.2
  - 1.2
  end_stop_stiffness: 0.0
  lock_force: 5.0
drive:
  supply_voltage: 16.0247625865781
  max_current: 10.0
  resistance: 1.0
  inductance: 0.0004
  torque_constant: 0.02
  back_emf_constant: 0.02
  gear_ratio: 750.0
  efficiency: 0.7
  rotor_inertia: 1.0e-06
  viscous_friction: 2.0e-06
  coulomb_friction: 0.002
