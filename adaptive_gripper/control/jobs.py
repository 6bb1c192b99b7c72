"""
What the driver loop takes and gives (pure): settings, a grasp's goal, job and outcome, a tick.

:class:`DriverSettings` holds the ``gripper_driver`` parameters the loop uses; the node builds it
from its parameters, ``adaptive-gripper simulate`` from ``config/gripper_driver.yaml``, so both run
a grasp with the same values.
"""

from concurrent.futures import Future
from dataclasses import dataclass, field
import math
from typing import Callable

from adaptive_gripper.control.grasp import GraspConfig, GraspStatus
from adaptive_gripper.hardware.interface import HardwareState
from adaptive_gripper.locating.locator import LocatingSnapshot
from adaptive_gripper.locating.stages import IDLE, stage_name
from adaptive_gripper.parts import PartSpec
import numpy as np


#: The longest grasp timeout, s of backend time: a goal or ``default_timeout`` beyond it is
#: refused (an hour; a grasp takes seconds).
MAX_TIMEOUT = 3600.0


@dataclass(frozen=True)
class DriverSettings:
    """
    The driver's settings (the ``gripper_driver`` parameters of the same names, SI units).

    :param control_rate: control ticks per second of backend time, Hz
    :param close_voltage: motor voltage while closing and clamping, V (0: the drive's supply,
        the design's ``drive.supply_voltage``)
    :param default_current: current limit of a goal asking for 0 A, A
    :param max_current: the largest current limit a goal may ask for (and the opening's), A
    :param default_timeout: timeout of a goal asking for 0 s, s of backend time
    :param goal_policy: 'reject' a goal during a grasp (ERROR_BUSY) or 'preempt' the grasp
    :param stall_window: the motor counts as stalled after this long at its current limit
        without progress, s
    :param feedback_rate: grasp feedback per second of backend time, Hz
    :param default_offset: simulation: a goal whose part is not in the gripper spawns it this
        far from the stop S, m ...
    :param default_yaw: ... turned by this angle about Z, rad
    :param tick_watchdog: a grasp tick later than this after the previous one ends the grasp
        (ERROR_CONTROL_STUCK), s of backend time
    """

    control_rate: float = 250.0
    # The grasp executor's own defaults: one source for both; the voltage is the design's.
    close_voltage: float = 0.0
    default_current: float = GraspConfig.current_limit
    max_current: float = 10.0
    default_timeout: float = GraspConfig.timeout
    goal_policy: str = 'reject'
    stall_window: float = GraspConfig.stall_time
    feedback_rate: float = 25.0
    default_offset: float = 0.03
    default_yaw: float = 0.0
    tick_watchdog: float = 0.1

    def __post_init__(self) -> None:
        """Validate the rate and the policy (the node checks ranges on set)."""
        if not (math.isfinite(self.control_rate) and self.control_rate > 0):
            raise ValueError(f'control_rate must be positive, got {self.control_rate}')
        if self.goal_policy not in ('reject', 'preempt'):
            raise ValueError(f"goal_policy must be reject or preempt, got '{self.goal_policy}'")

    @property
    def period(self) -> float:
        """Return the control period in s."""
        return 1.0 / self.control_rate

    def grasp_config(self, supply_voltage: float = math.nan) -> GraspConfig:
        """
        Return the grasp executor's configuration of these settings.

        :param supply_voltage: the drive's supply, V: the closing voltage when
            ``close_voltage`` is 0
        :raises ValueError: ``close_voltage`` is 0 and the supply is not a positive voltage
        """
        voltage = self.close_voltage or supply_voltage
        if not (math.isfinite(voltage) and voltage > 0):
            raise ValueError('close_voltage 0 closes at the supply voltage, and the drive gives '
                             f'none ({supply_voltage})')
        return GraspConfig(close_voltage=voltage, current_limit=self.default_current,
                           timeout=self.default_timeout, stall_time=self.stall_window)

    @classmethod
    def from_values(cls, values: dict) -> 'DriverSettings':
        """Return the settings among ``values`` (parameter name -> value; others ignored)."""
        names = {'sim.default_offset': 'default_offset', 'sim.default_yaw': 'default_yaw'}
        known = set(cls.__dataclass_fields__)
        picked = {names.get(name, name): value for name, value in values.items()
                  if names.get(name, name) in known}
        return cls(**picked)


@dataclass(frozen=True)
class GraspGoal:
    """A validated grasp goal, defaults filled in (SI units)."""

    part: PartSpec
    scheme: str
    max_current: float
    timeout: float


@dataclass(frozen=True)
class GraspOutcome:
    """
    How a grasp ended (the fields of the contract's Grasp result).

    :param success: located (and clamped or held)
    :param error_code: ERROR_* of :mod:`adaptive_gripper.control.grasp`
    :param message: what happened, in words
    :param location_time: first contact until located, s (0 when not located)
    :param total_time: from the start of closing until the end, s of backend time
    :param final: the locating state the grasp ended on
    :param error: short failure name ('' on success)
    :param start_stamp: backend time at the start of the grasp, s (nan: it never started)
    :param history: (onset time, stage) of the grasp's stages, backend time
    """

    success: bool
    error_code: int
    message: str
    location_time: float
    total_time: float
    final: LocatingSnapshot
    error: str = ''
    start_stamp: float = math.nan
    history: tuple = ()


FeedbackCallback = Callable[[LocatingSnapshot, HardwareState, float], None]


@dataclass
class GraspJob:
    """One grasp handed to the loop: the goal, its future, its feedback and a stop request."""

    goal: GraspGoal
    future: Future
    feedback: 'FeedbackCallback | None' = None
    stop: 'tuple[int, str] | None' = None
    status: GraspStatus = field(default_factory=GraspStatus)
    start_stamp: float = math.nan


@dataclass(frozen=True)
class TickOutput:
    """
    What one tick did, for the caller to publish.

    :param state: the hardware state of the tick
    :param locating: the locating state of the tick (what the grasp decided on)
    :param stalled: the motor is stalled (see :class:`StallDetector`)
    :param stepped: the backend advanced this tick (False: idle, a plain read)
    :param grasp_sample: a grasp ran this tick: ``locating`` is one of its control samples
    :param stage_changed: the locating stage differs from the previous tick's
    """

    state: HardwareState
    locating: LocatingSnapshot
    stalled: bool
    stepped: bool
    grasp_sample: bool
    stage_changed: bool


def idle_snapshot(stamp: float, stage: int = IDLE, source: str = 'contacts'
                  ) -> LocatingSnapshot:
    """Return a locating state with nothing known (no sample analysed), at ``stage``."""
    return LocatingSnapshot(stamp=float(stamp), stage=stage, stage_name=stage_name(stage),
                            rank=0, dof=6, determinant=0.0, condition_number=math.inf,
                            free_motions=np.eye(6), reactions=np.zeros(0),
                            reactions_positive=False, distance_to_stop=math.nan,
                            contact_count=0, source=source)
