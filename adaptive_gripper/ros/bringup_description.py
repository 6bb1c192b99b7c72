"""
What a bring-up starts: one description for ``adaptive-gripper bringup`` and the launch file.

Both start the ``gripper_driver`` executable's two nodes, ``gripper_driver`` and its
``locating_estimator``, in one process (the grasp decides on the locating state of each control
tick without a DDS round trip), in the namespace ``/gripper`` by default, from the shipped
parameter files, then the user's, then the options below, which win over both. The command line
(:mod:`adaptive_gripper.cli.bringup`) takes them as options (``--real-time-factor``), the launch
file (``launch/bringup.launch.py``) as launch arguments (``real_time_factor:=0``). Pure: no
rclpy, no launch.
"""

from typing import Any

#: The package and the executable that runs both nodes.
PACKAGE = 'adaptive_gripper'
EXECUTABLE = 'gripper_driver'
#: The nodes it starts, and their shipped parameter files (config/<node>.yaml), in this order.
NODES = ('gripper_driver', 'locating_estimator')
PARAMETER_FILES = tuple(f'{node}.yaml' for node in NODES)
#: The namespace of both nodes unless given.
NAMESPACE = 'gripper'

#: An option (a launch argument; ``--name`` on the command line) -> (the driver parameter it
#: sets, its type, what it is). Left empty, the files' value holds.
OPTIONS: dict[str, tuple[str, type, str]] = {
    'backend': ('backend', str, "hardware backend: simulation, roboclaw, fake (unset: the files', "
                                'simulation)'),
    'design': ('design', str, "mechanism: adaptive or rigid (unset: the files', adaptive)"),
    'real_time_factor': ('sim.real_time_factor', float, 'pace of the simulation: 1 real time, 0 '
                                                        "as fast as possible (unset: the files', "
                                                        '1)'),
    'discovery_wait': ('discovery_wait', float, 'seconds to look over DDS for a driver already '
                                                'running in the namespace before starting; 0: '
                                                "only this host's, for a ROS domain of its own "
                                                "(unset: the files', 5)"),
}

#: The launch file's arguments: name -> (default, description).
LAUNCH_ARGUMENTS: dict[str, tuple[str, str]] = {
    'namespace': (NAMESPACE, 'namespace of both nodes'),
    'params_file': ('', 'parameter file applied after the shipped ones (sections '
                        '/**/gripper_driver, /**/locating_estimator); empty: none'),
    **{name: ('', description) for name, (_, _, description) in OPTIONS.items()},
}


def driver_overrides(given: 'dict[str, Any]') -> dict[str, Any]:
    """
    Return the driver parameters the options set (parameter name -> typed value).

    :param given: option name -> value; None or '' (after strip) leaves the files' value
    :raises ValueError: an unknown option, or a value that is not of its type (one line)
    """
    overrides: dict[str, Any] = {}
    for name, value in given.items():
        if name not in OPTIONS:
            raise ValueError(f'unknown bring-up option {name!r}: expected '
                             f'{", ".join(OPTIONS)}')
        if value is None or (isinstance(value, str) and not value.strip()):
            continue
        parameter, kind, _ = OPTIONS[name]
        try:
            # a float for a float, so that '0' is not an integer for the double parameter
            overrides[parameter] = kind(value.strip() if isinstance(value, str) else value)
        except ValueError:
            raise ValueError(f'{name} must be a {kind.__name__}, got {value!r}') from None
    return overrides
