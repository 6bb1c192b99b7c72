# gripper_driver: every parameter, with its default. SI units.
# Read by `adaptive-gripper bringup` and launch/bringup.launch.py (`simulate` takes
# the same defaults).
# Each value is checked when set; a bad one is refused with a reason. An edited copy applies with
# `--ros-args --params-file FILE`, one value with `-p name:=value`.
# Written by `make parameters` from the node's parameter table
# (adaptive_gripper/nodes/driver_parameters.py): edit the table, not this file.
# The key `/**/gripper_driver` matches the node in any namespace (/gripper, /left, ...); a bare
# `gripper_driver:` would match only a node in the root namespace.
/**/gripper_driver:
  ros__parameters:
    backend: simulation  # hardware backend, by its entry-point name (group adaptive_gripper.backends) (read-only) [fake, roboclaw, simulation]
    serial:
      port: ''  # serial port of a serial backend, e.g. /dev/ttyACM0 ('': the one in the backend's config file) (read-only)
      baud: 0  # line speed of a serial backend, bit/s (0: the one in the backend's config file) (read-only)
    backend_config: ''  # the backend's YAML file ('': its default, e.g. config/roboclaw.yaml) (read-only)
    design: adaptive  # mechanism: the adaptive jaw (Section 3.2) or the rigid non-parallel jaw (Section 3.1) (read-only) [adaptive, rigid]
    design_file: ''  # the mechanism's design file: geometry, springs, stop, reach and drive, which every backend builds on ('': the packaged config/design/<design>.yaml) (read-only)
    discovery_wait: 5.0  # before it starts, how long the driver looks over DDS for a gripper_driver already running in its namespace on its ROS domain, s of wall time (Fast DDS may take 3 s to show one; one on this host is found at once by its lock; 0: the lock only, for a ROS domain nothing else uses, as in CI) (read-only) [0 .. 60]
    control_rate: 250.0  # control loop rate, Hz (backend steps per second of backend time; a serial drive at 115200 bit/s: at most about 200) (read-only) [100 .. 2000]
    clock: auto  # the control loop's time, which stamps and decides everything: simulated (one control period a tick while anything moves, published on /clock: a simulation, or a RoboClaw on an emulator in lockstep), steady (wall time: a real drive), or auto (simulated for a simulated backend, else steady) (read-only) [auto, simulated, steady]
    tick_watchdog: 0.1  # a grasp tick later than this after the previous one ends the grasp (ERROR_CONTROL_STUCK), s of the loop's time [0.02 .. 10]
    idle_rate: 10.0  # rate of joint_states, motor_state and locating_state while nothing is commanded and nothing moves, Hz (wall time) (read-only) [1 .. 250]
    close_voltage: 0.0  # motor voltage while closing and clamping, V (0: the supply, the design file's drive.supply_voltage; at most that supply) [0 .. 48]
    default_current: 2.0  # current limit of a goal that asks for 0 A, A [0.05 .. 100]
    max_current: 10.0  # largest current limit a goal may ask for, A (the paper's prototype: 10 A) [0.05 .. 100]
    default_timeout: 30.0  # timeout of a goal that asks for 0 s, s (backend time) [0.1 .. 3600]
    goal_policy: reject  # a goal arriving during a grasp: reject it with ERROR_BUSY, or preempt (cancel) the active grasp [reject, preempt]
    stall_window: 0.3  # a grasp is stalled when the motor current stays at its limit without progress for this long, s [0.01 .. 60]
    feedback_rate: 25.0  # grasp action feedback rate, Hz of backend time (at least 20) [20 .. 1000]
    frame_id: gripper  # frame of contacts, locating states and markers, and the root link of robot_description (the gripper frame: origin at the basing stop S) (read-only)
    joint_prefix: ''  # prefix of the joint names on joint_states, and of the joint and link names of robot_description (read-only)
    gripper_command:
      part: T1  # control_msgs GripperCommand and ParallelGripperCommand: the part a closing command grasps (a preset) [T1, T2, C, P]
      scheme: basic  # control_msgs gripper commands: the scheme of their grasps [basic, joint_b_fixed]
    sim:
      real_time_factor: 1.0  # pace of the simulated clock: 1 real time, 0 as fast as possible while anything moves (the steady clock keeps real time) (read-only) [0 .. 100]
      default_offset: 0.03  # simulation: a goal whose part is not in the gripper spawns it this far from the stop S, m [0 .. 1]
      default_yaw: 0.0  # simulation: a goal whose part is not in the gripper spawns it turned by this angle about Z, rad [-3.14159 .. 3.14159]
