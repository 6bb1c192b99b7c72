"""
The driver's view of its hardware backend: creation by name, workspace limits.

Backends are found by name in the registry (:mod:`adaptive_gripper.hardware.registry`: Python
entry points of the group ``adaptive_gripper.backends``); what a goal may ask of one comes from
its :attr:`~adaptive_gripper.hardware.interface.GripperHardware.capabilities`. Nothing here
knows a concrete backend.
"""

import math

from adaptive_gripper.hardware.interface import GripperHardware
from adaptive_gripper.hardware.registry import backend_names, create_backend as _create
from adaptive_gripper.ros.goals import GoalLimits

__all__ = ['backend_names', 'create_backend', 'goal_limits', 'max_offset', 'max_yaw']


def create_backend(name: str, design: str, options: 'dict | None' = None) -> GripperHardware:
    """
    Create and connect the backend ``name`` for ``design`` ('adaptive' or 'rigid').

    :param options: backend options (``port``, ``baud``, ``config``; see the registry)
    :raises ValueError: unknown backend or bad options
    """
    return _create(name, design, options)


def goal_limits(backend: GripperHardware, max_current: float, default_current: float,
                default_timeout: float) -> GoalLimits:
    """Return what goals may ask of ``backend``: currents, timeout and the jaws' reach (SI)."""
    capabilities = backend.capabilities
    reach = capabilities.reach
    sizes = {}
    if reach is not None:
        sizes = {'max_height': reach.max_height, 'max_width': reach.max_width,
                 'max_length': reach.max_length}
    return GoalLimits(design=backend.design, max_current=min(max_current,
                                                             capabilities.max_current),
                      default_current=default_current, default_timeout=default_timeout,
                      **sizes)


def max_offset(backend: GripperHardware) -> float:
    """Return the largest gap a (m) between a part and the stop S the jaws reach (inf: unknown)."""
    reach = backend.capabilities.reach
    return reach.max_offset if reach is not None else math.inf


def max_yaw(backend: GripperHardware) -> float:
    """Return the largest turn psi (rad, exclusive) a part may be spawned with (inf: no limit)."""
    return float(getattr(backend, 'max_yaw', math.inf))
