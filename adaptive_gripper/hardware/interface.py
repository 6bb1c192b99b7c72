"""
The hardware interface of the gripper, independent of any backend (no rclpy, no pybullet).

A driver commands a motor voltage (the backend enforces the current limit as a motor driver's
limiter would), locks or frees joint B where the mechanism allows it, and opens the jaws. It reads
a timestamped :class:`HardwareState`. A backend advances itself: the simulation by fixed physics
steps in :meth:`GripperHardware.step`, a real device by its own clock.

Frames: every position and direction is in the gripper frame: origin at the basing stop S on the
guide surface of rigid jaw 1; +Z the normal of the guide surface, pointing into the part; +X along
the guide, away from the stop (a part at distance ``a`` from S has its nearest face at x = a);
+Y = Z x X, along the part's long axis (length l). Units are SI.
"""

from abc import ABC, abstractmethod
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray


class HardwareError(RuntimeError):
    """A command the backend cannot carry out (unsupported, or refused in its present state)."""


class UnsupportedCommand(HardwareError):
    """The backend or mechanism has no such capability (e.g. joint B on the rigid design)."""


@dataclass(frozen=True)
class Contact:
    """
    A contact between the part and a gripper surface, in the gripper frame.

    :param body: gripper surface name: 'guide', 'wall', 'stop', 'contact_link', 'active_link', ...
    :param position: contact point [x, y, z] in m, shape (3,)
    :param normal: unit direction of the action of the gripper on the part, shape (3,)
    :param normal_force: normal force magnitude in N, >= 0
    """

    body: str
    position: NDArray[np.float64]
    normal: NDArray[np.float64]
    normal_force: float


@dataclass(frozen=True)
class MotorReading:
    """Motor driver state: voltage (V), current (A), output velocity (rad/s), position (rad)."""

    voltage: float
    current: float
    velocity: float
    position: float
    current_limit: float
    limiting: bool


@dataclass(frozen=True)
class HardwareState:
    """
    A timestamped reading of the whole gripper.

    :param stamp: backend time in s (simulation time for the simulation backend)
    :param motor: the motor driver's reading
    :param joint_names: names of the mechanism's joints, as published on ``joint_states``
    :param joint_positions: their positions (rad or m), same order
    :param joint_velocities: their velocities (rad/s or m/s), same order
    :param joint_b_locked: whether joint B is locked (False where the design has none)
    :param contacts: contacts on the part, or None when the backend cannot sense them
    :param faults: latched fault descriptions (empty when healthy)
    """

    stamp: float
    motor: MotorReading
    joint_names: tuple[str, ...]
    joint_positions: tuple[float, ...]
    joint_velocities: tuple[float, ...]
    joint_b_locked: bool
    contacts: 'tuple[Contact, ...] | None'
    faults: tuple[str, ...] = field(default=())


class GripperHardware(ABC):
    """What a driver can do with a gripper, whatever stands behind it."""

    @property
    @abstractmethod
    def design(self) -> str:
        """Return the mechanism's design name ('adaptive' or 'rigid')."""

    @property
    @abstractmethod
    def time_step(self) -> float:
        """Return the backend's own time step in s (physics step; a real device: its cycle)."""

    @abstractmethod
    def set_voltage(self, voltage: float) -> None:
        """Command the motor voltage in V (clipped to the supply; the current limit applies)."""

    @abstractmethod
    def set_current_limit(self, current: float) -> None:
        """Set the driver's current limit in A (positive, at most the hardware's maximum)."""

    @abstractmethod
    def set_joint_b_locked(self, locked: bool) -> None:
        """Lock or free joint B; raises :class:`UnsupportedCommand` where there is none."""

    @abstractmethod
    def open(self) -> None:  # noqa: A003 (the gripper's own verb, not the builtin)
        """Start opening the jaws (drive the motor back to its open position)."""

    @abstractmethod
    def step(self, duration: float) -> HardwareState:
        """Advance the backend by ``duration`` s (whole time steps) and return the new state."""

    @abstractmethod
    def read(self) -> HardwareState:
        """Return the latest state without advancing."""

    @abstractmethod
    def clear_faults(self) -> None:
        """Clear latched faults (the motor stays at 0 V until commanded again)."""

    def close(self) -> None:
        """Release the backend's resources (physics client, port); idempotent."""
