# A cheaper engine for the tests of the optimiser's machinery (the same seed on one and two
# workers, resume after a kill or SIGTERM, a Dask cluster, a best design that loads): they test
# the machinery, not the physics, and run dozens of grasps. The shipped engine, which the docs'
# numbers are measured on, is config/sim_adaptive.yaml; this is it at 60 solver iterations and
# a residual of 1e-4 (about twice as fast; parts clamped with joint B fixed sink into the guide
# and parts at rest may slide: docs/sim/adaptive.md, Limits).
design: adaptive
design_file: ''               # the mechanism simulated ('': config/design/adaptive.yaml)
simulation:
  time_step: 0.001            # s, fixed physics step (1 kHz)
  solver_iterations: 60
  solver_residual: 0.0001
  gravity: 9.81               # m/s^2
  tilt: 0.35                  # rad: the gripper is turned about X so the part's weight presses its
                              # end face on the wall (back plate): the 3-2-1 scheme's loading
  settle_time: 0.15           # s simulated after spawning a part, motor off, before a grasp
  contact_tolerance: 0.0002   # m: a gap up to this counts as touching
  merge_distance: 0.0005      # m: pybullet contact points closer than this on one surface merge
  render_size: [640, 480]     # px, PNG frames of --render
  cylinder_sides: 12          # a cylinder collides as a prism of this many sides: 12 rocks over
                              # its edges; 32 or more (with true_size) roll like a cylinder, which
                              # then rolls under the plate (docs/sim/adaptive.md, Limits)
  true_size: false            # the parts collide grown by pybullet's 1 mm hull margin: the
                              # sensorless model's tuning (config/sensorless.yaml) is fitted
                              # to them; true: hulls made smaller by the margin (true sizes)
  friction_anchor: false      # no friction anchors here (see sim_rigid.yaml): they keep a sliding
                              # prism's contact points together, and the contact locator then
                              # sees rank 4 where the supports give 5
readings:                     # what the simulated drive reports, as a real drive would
  current_resolution: 0.0     # A: the current rounded to this (a RoboClaw reports 10 mA steps:
                              # 0.01); 0: the motor model's value
  read_skew: 0.0              # s: the current read this long after the encoder in a tick (a
                              # RoboClaw's reads at 115200 baud: about 0.002); 0: all at once
  stop_switch: false          # a switch in the face of S reports the part on it (HardwareState.
                              # stop_switch; the model source then locates on it)
  stop_switch_force: 0.0      # N on S that closes it (0: on touch, a presence sensor)
friction:                     # pybullet multiplies the two bodies' factors: the part has 1, so
  part: 1.0                   # each pair takes the gripper surface's factor (the design file's)
part_density: 1050.0          # kg/m^3 of the simulated parts: ABS
