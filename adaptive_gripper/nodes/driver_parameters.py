"""
The parameters of the ``gripper_driver`` node: name, typed default, description and range.

Each reads alone in ``ros2 param describe``; the defaults are the driver loop's
(:class:`~adaptive_gripper.control.jobs.DriverSettings`), which ``adaptive-gripper simulate``
uses too. ``docs/CONTRACT.md`` lists them (``test/test_contract_doc.py`` keeps the two equal).
"""

import math

from adaptive_gripper.control.grasp import SCHEMES
from adaptive_gripper.control.jobs import DriverSettings, MAX_TIMEOUT
from adaptive_gripper.hardware.registry import backend_names
from adaptive_gripper.parts import PRESETS
from adaptive_gripper.ros.parameters import ParameterSpec
from adaptive_gripper.ros.presence import DISCOVERY_WAIT

# The defaults are the driver loop's (DriverSettings), which simulate uses too.
DEFAULTS = DriverSettings()

PARAMETERS = [
    ParameterSpec('backend', 'simulation', 'hardware backend, by its entry-point name (group '
                  'adaptive_gripper.backends)', choices=backend_names(), read_only=True),
    ParameterSpec('serial.port', '', 'serial port of a serial backend, e.g. /dev/ttyACM0 '
                  "('': the one in the backend's config file)", read_only=True),
    ParameterSpec('serial.baud', 0, 'line speed of a serial backend, bit/s (0: the one in the '
                  "backend's config file)", read_only=True),
    ParameterSpec('backend_config', '', "the backend's YAML file ('': its default, e.g. "
                  'config/roboclaw.yaml)', read_only=True),
    ParameterSpec('design', 'adaptive', 'mechanism: the adaptive jaw (Section 3.2) or the rigid '
                  'non-parallel jaw (Section 3.1)', choices=('adaptive', 'rigid'), read_only=True),
    ParameterSpec('design_file', '', "the mechanism's design file: geometry, springs, stop, "
                  "reach and drive, which every backend builds on ('': the packaged "
                  'config/design/<design>.yaml)', read_only=True),
    ParameterSpec('discovery_wait', DISCOVERY_WAIT, 'before it starts, how long the driver looks '
                  'over DDS for a gripper_driver already running in its namespace on its ROS '
                  'domain, s of wall time (Fast DDS may take 3 s to show one; one on this host '
                  'is found at once by its lock; 0: the lock only, for a ROS domain nothing else '
                  'uses, as in CI)', minimum=0.0, maximum=60.0, read_only=True),
    ParameterSpec('control_rate', DEFAULTS.control_rate,
                  'control loop rate, Hz (backend steps per second of '
                  'backend time; a serial drive at 115200 bit/s: at most about 200)',
                  minimum=100.0, maximum=2000.0, read_only=True),
    ParameterSpec('clock', 'auto', "the control loop's time, which stamps and decides "
                  'everything: simulated (one control period a tick while anything moves, '
                  'published on /clock: a simulation, or a RoboClaw on an emulator in lockstep), '
                  'steady (wall time: a real drive), or auto (simulated for a simulated backend, '
                  'else steady)', choices=('auto', 'simulated', 'steady'), read_only=True),
    ParameterSpec('tick_watchdog', DEFAULTS.tick_watchdog,
                  'a grasp tick later than this after the previous one '
                  "ends the grasp (ERROR_CONTROL_STUCK), s of the loop's time", minimum=0.02,
                  maximum=10.0),
    ParameterSpec('idle_rate', 10.0, 'rate of joint_states, motor_state and locating_state '
                  'while nothing is commanded and nothing moves, Hz (wall time)', minimum=1.0,
                  maximum=250.0, read_only=True),
    ParameterSpec('close_voltage', DEFAULTS.close_voltage,
                  'motor voltage while closing and clamping, V (0: the supply, the design '
                  "file's drive.supply_voltage; at most that supply)",
                  minimum=0.0, maximum=48.0),
    ParameterSpec('default_current', DEFAULTS.default_current,
                  'current limit of a goal that asks for 0 A, A',
                  minimum=0.05, maximum=100.0),
    ParameterSpec('max_current', DEFAULTS.max_current,
                  'largest current limit a goal may ask for, A (the '
                  "paper's prototype: 10 A)", minimum=0.05, maximum=100.0),
    ParameterSpec('default_timeout', DEFAULTS.default_timeout,
                  'timeout of a goal that asks for 0 s, s (backend '
                  'time)', minimum=0.1, maximum=MAX_TIMEOUT),
    ParameterSpec('goal_policy', DEFAULTS.goal_policy,
                  'a goal arriving during a grasp: reject it with '
                  'ERROR_BUSY, or preempt (cancel) the active grasp',
                  choices=('reject', 'preempt')),
    ParameterSpec('stall_window', DEFAULTS.stall_window,
                  'a grasp is stalled when the motor current stays at its limit without '
                  'progress for this long, s', minimum=0.01, maximum=60.0),
    ParameterSpec('feedback_rate', DEFAULTS.feedback_rate,
                  'grasp action feedback rate, Hz of backend time (at '
                  'least 20)', minimum=20.0, maximum=1000.0),
    ParameterSpec('frame_id', 'gripper', 'frame of contacts, locating states and markers, and '
                  'the root link of robot_description (the gripper frame: origin at the basing '
                  'stop S)', read_only=True),
    ParameterSpec('joint_prefix', '', 'prefix of the joint names on joint_states, and of the '
                  'joint and link names of robot_description', read_only=True),
    ParameterSpec('gripper_command.part', 'T1', 'control_msgs GripperCommand and '
                  'ParallelGripperCommand: the part a closing command grasps (a preset)',
                  choices=tuple(PRESETS)),
    ParameterSpec('gripper_command.scheme', 'basic', 'control_msgs gripper commands: the scheme '
                  'of their grasps', choices=tuple(SCHEMES)),
    ParameterSpec('sim.real_time_factor', 1.0, 'pace of the simulated clock: 1 real time, 0 as '
                  'fast as possible while anything moves (the steady clock keeps real time)',
                  minimum=0.0, maximum=100.0, read_only=True),
    ParameterSpec('sim.default_offset', DEFAULTS.default_offset,
                  'simulation: a goal whose part is not in the '
                  'gripper spawns it this far from the stop S, m', minimum=0.0, maximum=1.0),
    ParameterSpec('sim.default_yaw', DEFAULTS.default_yaw,
                  'simulation: a goal whose part is not in the gripper '
                  'spawns it turned by this angle about Z, rad', minimum=-math.pi,
                  maximum=math.pi),
]


#: Parameters of earlier versions: old name -> what it is now.
RENAMED = {'supply_voltage': 'close_voltage (the closing voltage; the supply is the design '
                             "file's drive.supply_voltage)"}


def check_currents(values: dict) -> 'str | None':
    """Refuse a default current above the maximum current (the reason, or None)."""
    if values['default_current'] > values['max_current']:
        return (f"default_current {values['default_current']:g} A exceeds max_current "
                f"{values['max_current']:g} A")
    return None
