"""
The driver's view of its hardware backend: creation by name, workspace limits, open jaws.

Only the simulation backend exists; a serial backend would be created here from its port.
"""

import math

from adaptive_gripper.hardware.interface import GripperHardware
from adaptive_gripper.ros.goals import GoalLimits

BACKENDS = ('simulation',)


def create_backend(name: str, design: str) -> GripperHardware:
    """
    Create the backend ``name`` for ``design`` ('adaptive' or 'rigid').

    :raises ValueError: unknown backend
    """
    if name != 'simulation':
        raise ValueError(f"unknown backend '{name}': use one of {', '.join(BACKENDS)}")
    # Imported here: pybullet is needed only when the simulation backend is chosen.
    from adaptive_gripper.hardware.sim_backend import create_simulation
    return create_simulation(design=design)


def goal_limits(backend: GripperHardware, max_current: float, default_current: float,
                default_timeout: float) -> GoalLimits:
    """Return what goals may ask of ``backend``: currents, timeout and the jaws' reach (SI)."""
    reach = getattr(getattr(backend, 'model', None), 'reach', None)
    sizes = {}
    if reach is not None:
        sizes = {'max_height': reach.max_height, 'max_width': reach.max_width,
                 'max_length': reach.max_length}
    return GoalLimits(design=backend.design, max_current=max_current,
                      default_current=default_current, default_timeout=default_timeout,
                      **sizes)


def max_offset(backend: GripperHardware) -> float:
    """Return the largest gap a (m) between a part and the stop S the jaws reach (inf: unknown)."""
    reach = getattr(getattr(backend, 'model', None), 'reach', None)
    return reach.max_offset if reach is not None else math.inf


def max_yaw(backend: GripperHardware) -> float:
    """Return the largest turn psi (rad, exclusive) a part may be spawned with (inf: no limit)."""
    return float(getattr(backend, 'max_yaw', math.inf))
