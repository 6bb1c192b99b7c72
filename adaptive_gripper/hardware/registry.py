"""
Hardware backends by name: Python entry points of the group ``adaptive_gripper.backends``.

A backend package declares, in its setup.py or pyproject.toml::

    entry_points={'adaptive_gripper.backends': ['mydrive = my_package.drive:create']}

where ``create(design: str, options: dict) -> GripperHardware`` makes the backend (not yet
connected: the driver calls its ``open()``). ``options`` holds the driver's backend options
(``port``, ``baud``, ``config``: see :func:`create_backend`), each backend taking what it needs.
This package declares ``simulation``, ``roboclaw`` and ``fake``; the same three are known here
too, so that a source tree that was never installed still finds them. No rclpy, no pybullet:
a backend's module is imported only when it is created.
"""

from importlib import import_module
from importlib.metadata import entry_points
from typing import Any, Callable

from adaptive_gripper.hardware.interface import GripperHardware

GROUP = 'adaptive_gripper.backends'

#: The backends of this package (what setup.py declares), for an uninstalled source tree.
BUILTIN = {
    'simulation': 'adaptive_gripper.sim.backend:create_backend',
    'roboclaw': 'adaptive_gripper.hardware.roboclaw:create_backend',
    'fake': 'adaptive_gripper.hardware.fake:create_backend',
}

Factory = Callable[[str, dict], GripperHardware]


def backend_names() -> tuple[str, ...]:
    """Return the names of every backend found, sorted."""
    return tuple(sorted(set(BUILTIN) | {point.name for point in entry_points(group=GROUP)}))


def _load(target: str) -> Factory:
    module, _, name = target.partition(':')
    return getattr(import_module(module), name)


def find_backend(name: str) -> Factory:
    """
    Return the factory of the backend ``name``.

    :raises ValueError: no backend of that name
    """
    for point in entry_points(group=GROUP):
        if point.name == name:
            return point.load()
    if name in BUILTIN:
        return _load(BUILTIN[name])
    raise ValueError(f"unknown backend '{name}': use one of {', '.join(backend_names())}")


def create_backend(name: str, design: str = 'adaptive',
                   options: 'dict[str, Any] | None' = None) -> GripperHardware:
    """
    Create the backend ``name`` for ``design`` ('adaptive' or 'rigid') and connect it.

    :param options: backend options: ``port`` (serial device), ``baud`` (bit/s), ``config``
        (the backend's YAML file, '' for its default); a backend ignores those it has no use for
    :raises ValueError: unknown backend, or options it refuses
    :raises HardwareError: the device cannot be reached
    """
    backend = find_backend(name)(design, dict(options or {}))
    try:
        backend.open()
    except Exception:
        backend.close()
        raise
    return backend
