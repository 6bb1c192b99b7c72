# The pybullet engine's settings for the adaptive gripper, SI units. The mechanism itself (linkage,
# springs, stop, reach, friction of its surfaces, drive) is the design file, design_file below.
# These knobs are the simulation's own, tuned with the tests and Table I: a real gripper has none.
design: adaptive
design_file: ''               # the mechanism simulated ('': config/design/adaptive.yaml)
simulation:
  time_step: 0.001            # s, fixed physics step (1 kHz)
  solver_iterations: 200      # enough for the clamp: a part held with joint B fixed sinks at most
                              # 0.2 mm into the guide (60 let T2 sink 2-3 mm and turn off the wall)
  solver_residual: 1.0e-9     # the solver stops iterating below this residual: at 1e-4 a
                              # part at rest slid up to 1 mm (0.9 mm/s) once the rest of
                              # the scene converged; at 1e-8 and below, under 0.01 mm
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
