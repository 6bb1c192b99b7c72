"""
The hardware interface of the gripper, independent of any backend (no rclpy, no pybullet).

The seam is what a real motor drive offers, cycled the way ros2_control cycles its hardware. A
driver :meth:`~GripperHardware.write` s a :class:`DriveCommand` (motor voltage, i.e. duty times
the supply; the drive's current limit, which the drive enforces as its limiter would; the joint-B
lock where the mechanism has one) and, once a control tick, :meth:`~GripperHardware.read` s the
state at the time and period its loop hands over: a :class:`HardwareState` stamped with that time
(encoder position and velocity, current, supply voltage, lock state, the drive's faults, and the
part's contacts only where the backend senses them, else None). The loop owns the clock
(:mod:`adaptive_gripper.control.clock`): a simulation advances its physics by the period, a real
drive reads its sensors now (the loop's pacing let the period pass); no backend keeps a clock or
paces itself. :attr:`~GripperHardware.capabilities` says what the backend senses, its limits
(stroke, current range, the jaws' reach) and whether its plant moves in real time;
:meth:`open` and :meth:`close` make and end the connection.

The simulation's extra controls (spawn a part, reset the scene, inject a fault) are a separate
interface, :class:`SimulationControls`, that only a simulation implements: a driver offers its
``sim/*`` services only when its backend is one (``isinstance``, never a backend's name).

Frames: every position and direction is in the gripper frame: origin at the basing stop S on the
guide surface of rigid jaw 1; +Z the normal of the guide surface, pointing into the part; +X along
the guide, away from the stop (a part at distance ``a`` from S has its nearest face at x = a);
+Y = Z x X, along the part's long axis (length l). Units are SI.
"""

from abc import ABC, abstractmethod
from dataclasses import dataclass, field
import math
from typing import Iterable

import numpy as np
from numpy.typing import NDArray


class HardwareError(RuntimeError):
    """A command the backend cannot carry out (unsupported, or refused in its present state)."""


class UnsupportedCommand(HardwareError):
    """The backend or mechanism has no such capability (e.g. joint B on the rigid design)."""


class LinkError(HardwareError):
    """The connection to the device failed (timeout, bad CRC, the port vanished); names it."""


#: Kinds of drive fault a backend reports in :attr:`HardwareState.fault_kinds` (a driver maps
#: each to its grasp error code; any other kind is a generic hardware fault).
FAULT_KINDS = ('motor_stall', 'encoder_loss', 'power_loss', 'part_slip', 'backend_exception',
               'stuck_tick', 'link', 'drive')


@dataclass(frozen=True)
class DriveCommand:
    """
    One write to the drive; a field left None keeps its present value.

    :param voltage: motor voltage in V (the drive's duty times its supply; positive closes)
    :param current_limit: the drive's current limit in A
    :param joint_b_locked: lock (True) or free (False) joint B
    """

    voltage: 'float | None' = None
    current_limit: 'float | None' = None
    joint_b_locked: 'bool | None' = None


@dataclass(frozen=True)
class Reach:
    """
    What a part must satisfy to be within the jaws (a driver validates goals against it).

    :param max_height: tallest section the open jaw clears, m
    :param max_width: widest section the guide holds, m
    :param max_offset: largest gap a between the part and the stop S, m
    :param max_length: longest part between the wall(s), m
    """

    max_height: float
    max_width: float
    max_offset: float
    max_length: float


@dataclass(frozen=True)
class Capabilities:
    """
    What a backend senses and its limits (SI units).

    :param senses_contacts: the backend reports the part's contacts (tactile sensing or a
        simulation); False: :attr:`HardwareState.contacts` is None and a grasp needs the
        sensorless (model) estimator
    :param senses_current: the drive measures the motor current
    :param senses_supply: the drive measures its supply voltage
    :param joint_b_lock: joint B can be locked
    :param stroke: the motor (gear output) angle range of the jaw, rad: (open, closed)
    :param min_current: smallest current limit the drive takes, A
    :param max_current: largest current limit the drive takes, A
    :param supply_voltage: nominal supply of the drive, V
    :param reach: the jaws' workspace (None: unknown)
    :param real_time: the plant moves in real time on its own (a real drive): the loop runs on
        the steady clock; False: it moves only as the loop lets time pass (a simulation), and
        the loop runs on the simulated clock
    :param motor_joint: the name of the joint the motor drives, as in the state's joint names
    :param output_torque_per_amp: the motor's torque at the gear output per ampere of motor
        current, eta N Kt, N m/A (nan: unknown); with the measured current it gives the motor
        joint's effort on ``joint_states``
    :param senses_stop: a switch at the basing stop S reports whether the part is on it
        (:attr:`HardwareState.stop_switch` is True or False; without one it is None)
    :param current_resolution: the smallest step of the current reading, A (a RoboClaw: 0.01;
        0: unknown or finer than anything the thresholds use); a source's current thresholds
        are at least this
    """

    senses_contacts: bool
    senses_current: bool = True
    senses_supply: bool = True
    joint_b_lock: bool = False
    stroke: tuple[float, float] = (0.0, math.inf)
    min_current: float = 0.0
    max_current: float = math.inf
    supply_voltage: float = math.nan
    reach: 'Reach | None' = None
    real_time: bool = True
    motor_joint: str = 'joint_o'
    output_torque_per_amp: float = math.nan
    senses_stop: bool = False
    current_resolution: float = 0.0


@dataclass(frozen=True)
class Contact:
    """
    One contact between the part and a gripper surface, in the gripper frame.

    A sample's contacts travel as one array (:data:`CONTACT_DTYPE`, :func:`contact_array`);
    a contact is the record a backend or a user writes one of them down with.

    :param body: gripper surface name: 'guide', 'wall', 'stop', 'contact_link', 'active_link', ...
    :param position: contact point [x, y, z] in m, shape (3,)
    :param normal: unit direction of the action of the gripper on the part, shape (3,)
    :param normal_force: normal force magnitude in N, >= 0
    :param friction: the tangential (friction) force of the surface on the part, N, shape (3,)
        (zeros where the sensor measures normal forces only)
    """

    body: str
    position: NDArray[np.float64]
    normal: NDArray[np.float64]
    normal_force: float
    friction: NDArray[np.float64] = field(default_factory=lambda: np.zeros(3))


#: Longest gripper surface name a contact array holds.
BODY_LENGTH = 32
#: The contacts of one sample, one structured array of this dtype, one element per contact: the
#: fields of :class:`Contact` (``body`` a surface name of at most :data:`BODY_LENGTH`
#: characters; ``position``, ``normal`` and ``friction`` of shape (3,)).
CONTACT_DTYPE = np.dtype([('body', f'U{BODY_LENGTH}'), ('position', np.float64, (3,)),
                          ('normal', np.float64, (3,)), ('normal_force', np.float64),
                          ('friction', np.float64, (3,))])


def contact_array(contacts: 'Iterable[Contact] | NDArray[np.void] | None'
                  ) -> NDArray[np.void]:
    """
    Return the contacts of a sample as one array of :data:`CONTACT_DTYPE`.

    :param contacts: an array of that dtype (returned as it is), or :class:`Contact` s, or None
        (no contact: an empty array)
    :raises ValueError: a surface name longer than :data:`BODY_LENGTH`
    """
    if isinstance(contacts, np.ndarray) and contacts.dtype == CONTACT_DTYPE:
        return contacts
    records = [(c.body, c.position, c.normal, c.normal_force, c.friction)
               for c in contacts or ()]
    for body, *_ in records:
        if len(body) > BODY_LENGTH:
            raise ValueError(f'surface name {body!r} is longer than {BODY_LENGTH} characters')
    return np.array(records, dtype=CONTACT_DTYPE)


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

    :param stamp: the driver loop's time of the reading, s (the ``time`` it was read at)
    :param motor: the motor driver's reading
    :param joint_names: names of the mechanism's joints, as published on ``joint_states``
    :param joint_positions: their positions (rad or m), same order
    :param joint_velocities: their velocities (rad/s or m/s), same order
    :param joint_b_locked: whether joint B is locked (False where the design has none)
    :param contacts: the contacts on the part, one array of :data:`CONTACT_DTYPE` (see
        :func:`contact_array`), or None when the backend cannot sense them
    :param faults: latched fault descriptions (empty when healthy)
    :param fault_kinds: the kind of each fault (one of :data:`FAULT_KINDS`), same order
    :param supply_voltage: the drive's supply voltage in V (nan: not measured)
    :param stop_switch: the switch at the stop S is closed (the part is on S); None: the
        backend has no such switch (:attr:`Capabilities.senses_stop`)
    """

    stamp: float
    motor: MotorReading
    joint_names: tuple[str, ...]
    joint_positions: tuple[float, ...]
    joint_velocities: tuple[float, ...]
    joint_b_locked: bool
    contacts: 'NDArray[np.void] | None'
    faults: tuple[str, ...] = field(default=())
    fault_kinds: tuple[str, ...] = field(default=())
    supply_voltage: float = math.nan
    stop_switch: 'bool | None' = None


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

    @property
    @abstractmethod
    def capabilities(self) -> Capabilities:
        """Return what the backend senses and its limits."""

    @abstractmethod
    def write(self, command: DriveCommand) -> None:
        """
        Send ``command`` to the drive (fields left None keep their values).

        It takes effect at the loop's present time, that of the last :meth:`read`.

        :raises ValueError: a value out of range (nothing is changed then)
        :raises UnsupportedCommand: joint B on a mechanism without one
        :raises LinkError: the device did not take it
        """

    @abstractmethod
    def open_jaws(self) -> None:
        """Start opening the jaws (drive the motor back to its open position, then stop)."""

    @abstractmethod
    def read(self, time: float, period: float) -> HardwareState:
        """
        Return the state at the loop's ``time``, ``period`` s after the previous read.

        A simulation advances its physics by ``period`` (in whole time steps; what does not
        fill one is carried to the next read); a real device reads its sensors now. Period 0:
        no time has passed, and the last reading stands (no device is asked). The state is
        stamped ``time``.

        :param time: the loop's time, s
        :param period: the loop's time since the previous read, s (>= 0)
        :raises ValueError: a negative or non-finite period or time
        """

    @property
    @abstractmethod
    def state(self) -> HardwareState:
        """Return the last state read (no device is asked, no time passes)."""

    @abstractmethod
    def clear_faults(self) -> None:
        """Clear latched faults, reconnecting a lost link (the motor stays at 0 V)."""

    def open(self) -> None:  # noqa: A003 (the connection's verb, as in pyserial)
        """Make the connection to the device (idempotent; a simulation is always connected)."""

    def close(self) -> None:
        """Release the backend's resources (physics client, port); idempotent."""

    # Helpers over :meth:`write`, one field each.

    def set_voltage(self, voltage: float) -> None:
        """Command the motor voltage in V (clipped to the supply; the current limit applies)."""
        self.write(DriveCommand(voltage=voltage))

    def set_current_limit(self, current: float) -> None:
        """Set the driver's current limit in A (positive, at most the hardware's maximum)."""
        self.write(DriveCommand(current_limit=current))

    def set_joint_b_locked(self, locked: bool) -> None:
        """Lock or free joint B; raises :class:`UnsupportedCommand` where there is none."""
        self.write(DriveCommand(joint_b_locked=locked))


class SimulationControls(ABC):
    """The simulation's extra controls: only a simulated backend implements them."""

    @abstractmethod
    def spawn_part(self, part: 'object', offset: float, yaw: float = 0.0) -> None:
        """
        Place ``part`` (a :class:`~adaptive_gripper.parts.PartSpec`) in a fresh scene.

        :param offset: a, the gap between the part and the stop S, m
        :param yaw: psi, the part's turn about +Z, rad
        :raises ValueError: a placement the simulation refuses (nothing changes then)
        """

    @abstractmethod
    def reset(self) -> None:
        """Return to a fresh scene: no part, jaws open, joint B free, motor off, no faults."""

    @abstractmethod
    def inject_fault(self, kind: str, duration: float = 0.0) -> str:
        """
        Inject a fault of ``kind`` (see :data:`SIM_FAULTS`) from the next read on.

        A ``stuck_tick`` is the control loop's, not the plant's: the driver loop injects it on
        its clock (:meth:`~adaptive_gripper.control.clock.LoopClock.delay`).

        :param duration: the stuck tick's length, s (0: the default); other kinds ignore it
        :return: what was injected, in words
        :raises ValueError: an unknown kind or a bad duration (nothing is injected)
        """


#: The faults a simulation injects (:meth:`SimulationControls.inject_fault`). A ``part_jam``
#: wedges the part where it lies; the drive reports nothing (a sensorless source must find it).
SIM_FAULTS = ('motor_stall', 'encoder_loss', 'power_loss', 'part_slip', 'backend_exception',
              'stuck_tick', 'part_jam')


def check_sim_fault(kind: str, duration: float) -> None:
    """
    Check a fault request: ``kind`` one of :data:`SIM_FAULTS`, ``duration`` within [0, 10] s.

    :raises ValueError: naming what is wrong
    """
    if kind not in SIM_FAULTS:
        raise ValueError(f"unknown fault '{kind}': use one of {', '.join(SIM_FAULTS)}")
    if not (math.isfinite(duration) and 0.0 <= duration <= 10.0):
        raise ValueError(f'duration must be within [0, 10] s, got {duration}')


def check_cycle(time: float, period: float) -> None:
    """
    Check the arguments of :meth:`GripperHardware.read`: a finite time, a period >= 0.

    :raises ValueError: naming what is wrong
    """
    if not math.isfinite(time):
        raise ValueError(f'time must be a finite number of s, got {time}')
    if not (math.isfinite(period) and period >= 0.0):
        raise ValueError(f'period must be a non-negative number of s, got {period}')
