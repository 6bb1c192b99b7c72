"""
The stages of the locating process as a state machine with hysteresis (pure).

Stages (constants equal to the contract's LocatingState): approach (closing, nothing touches the
part), adapting (the paper's Stage 1: the contact link touches, the part is at rest), locating
(Stage 2: the part moves along the guide toward the stop S), located (on the stop S at full rank,
eq. 8), clamped (located, and the supports balance the clamping wrench pushing alone, with a
margin). A stage is entered when its condition has held for ``confirm_time``; once located (or
clamped), the machine falls back only when its condition has been lost for ``drop_time``: to
LOCATED when the part is still located but no longer clamped, else to LOCATING.

The machine reads the few attributes it needs from an observation (duck-typed):
``clamp_touching``, ``located``, ``clamped`` and ``distance_to_stop``, whatever computes them: the
:class:`~adaptive_gripper.locating.observer.ContactObserver` from contacts, or a model.
"""

from dataclasses import dataclass
import math
from typing import Any, Optional

IDLE = 0
APPROACH = 1
ADAPTING = 2
LOCATING = 3
LOCATED = 4
CLAMPED = 5
RELEASING = 6
FAILED = 7

STAGE_NAMES = {IDLE: 'IDLE', APPROACH: 'APPROACH', ADAPTING: 'ADAPTING', LOCATING: 'LOCATING',
               LOCATED: 'LOCATED', CLAMPED: 'CLAMPED', RELEASING: 'RELEASING', FAILED: 'FAILED'}


# Stamps are sums of fixed steps: compare durations with a tolerance far below one step, so
# that a run gives the same stages whatever the absolute time it starts at.
_TIME_EPSILON = 1e-9


def has_elapsed(since: float, stamp: float, duration: float) -> bool:
    """Whether ``duration`` s have passed from ``since`` to ``stamp``."""
    return stamp - since >= duration - _TIME_EPSILON


def is_located(stage: int) -> bool:
    """Whether a stage says located: LOCATED or CLAMPED (FAILED and RELEASING come after)."""
    return stage in (LOCATED, CLAMPED)


def stage_name(stage: int) -> str:
    """Return the name of a stage constant (ValueError for an unknown one)."""
    try:
        return STAGE_NAMES[stage]
    except KeyError:
        raise ValueError(f'unknown locating stage {stage}') from None


@dataclass(frozen=True)
class StageConfig:
    """
    Thresholds of the stage machine.

    :param confirm_time: a stage's condition must hold this long (s) before it is entered
    :param drop_time: a located (clamped) part's condition must be lost this long (s) before the
        stage falls back
    :param moving_speed: the part moves toward the stop when its gap shrinks faster than
        this (m/s)
    :param speed_window: time window (s) over which the gap's rate of change is measured
    """

    confirm_time: float = 0.02
    drop_time: float = 0.05
    moving_speed: float = 0.003
    speed_window: float = 0.04

    def __post_init__(self) -> None:
        """Validate: every time and the speed non-negative, the window positive."""
        for name in ('confirm_time', 'drop_time', 'moving_speed'):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0):
                raise ValueError(f'{name} must be a non-negative finite number, got {value}')
        if not (math.isfinite(self.speed_window) and self.speed_window > 0):
            raise ValueError(f'speed_window must be positive, got {self.speed_window}')


class StageMachine:
    """
    Follows the locating stages from a stream of observations.

    ``history`` lists ``(onset time, stage)`` in order; the onset is when the stage's condition
    began to hold, not when it was confirmed.
    """

    def __init__(self, config: 'StageConfig | None' = None) -> None:
        """Create an idle machine with ``config`` (None: the defaults)."""
        self.config = config or StageConfig()
        self.reset()

    def reset(self) -> None:
        """Return to IDLE and forget the history."""
        self.stage = IDLE
        self.history: list[tuple[float, int]] = []
        self.contact_time: Optional[float] = None
        self.located_time: Optional[float] = None
        self.failure = ''
        self._onsets: dict[int, float] = {}
        self._lost_since: Optional[float] = None
        self._gaps: list[tuple[float, float]] = []

    def _enter(self, stamp: float, stage: int) -> None:
        self.stage = stage
        self.history.append((stamp, stage))

    def start(self, stamp: float) -> int:
        """Begin a grasp: the jaws close (APPROACH)."""
        self.reset()
        self._enter(stamp, APPROACH)
        return self.stage

    def fail(self, stamp: float, reason: str) -> int:
        """End in FAILED with ``reason``."""
        self.failure = reason
        self._enter(stamp, FAILED)
        return self.stage

    def release(self, stamp: float) -> int:
        """Mark the jaws opening (RELEASING)."""
        self._enter(stamp, RELEASING)
        return self.stage

    @property
    def location_time(self) -> Optional[float]:
        """Return the time in s from the contact link's first contact until located, or None."""
        if self.contact_time is None or self.located_time is None:
            return None
        return self.located_time - self.contact_time

    def part_speed(self) -> float:
        """Return the rate (m/s) at which the gap to the stop shrinks over the speed window."""
        if len(self._gaps) < 2:
            return 0.0
        (t0, gap0), (t1, gap1) = self._gaps[0], self._gaps[-1]
        return (gap0 - gap1) / (t1 - t0) if t1 > t0 else 0.0

    def _track_gap(self, stamp: float, gap: float) -> None:
        if not math.isfinite(gap):
            return
        self._gaps.append((stamp, gap))
        window = self.config.speed_window
        while len(self._gaps) > 2 and has_elapsed(self._gaps[1][0], stamp, window):
            self._gaps.pop(0)

    def _candidate(self, observation: Any) -> int:
        if observation.located:
            return CLAMPED if observation.clamped else LOCATED
        if not observation.clamp_touching:
            return APPROACH
        if self.part_speed() > self.config.moving_speed:
            return LOCATING
        return ADAPTING

    def update(self, stamp: float, observation: Any, contact_onset: Optional[float] = None,
               located_onset: Optional[float] = None,
               moving_onset: Optional[float] = None) -> int:
        """
        Feed one observation (at time ``stamp`` in s); return the stage.

        IDLE, RELEASING and FAILED are left only by :meth:`start`.

        :param contact_onset: when the clamping contact began, s, if before ``stamp`` (a source
            that could not read it earlier: the model during the drive's start transient);
            None: at ``stamp``
        :param located_onset: when the evidence that the part is located began, s, if before
            ``stamp`` (the model: the current began to rise before its step was read as one);
            None: at ``stamp``
        :param moving_onset: when the part began to move toward the stop, s, if before
            ``stamp`` (the model: its part is dragged from the angle of its first contact, read
            ``contact_time`` later); None: at ``stamp``
        """
        if self.stage in (IDLE, RELEASING, FAILED):
            return self.stage
        self._track_gap(stamp, observation.distance_to_stop)
        if observation.clamp_touching and self.contact_time is None:
            self.contact_time = stamp if contact_onset is None else min(contact_onset, stamp)
            if contact_onset is not None and self.stage < ADAPTING:
                self._onsets.setdefault(ADAPTING, self.contact_time)
        candidate = self._candidate(observation)
        if self.stage >= LOCATED and candidate < self.stage:
            self._lost_since = stamp if self._lost_since is None else self._lost_since
            if has_elapsed(self._lost_since, stamp, self.config.drop_time):
                self._lost_since = None
                self._onsets.clear()
                if candidate >= LOCATED:
                    # Still located, no longer clamped.
                    self._enter(stamp, LOCATED)
                else:
                    self.located_time = None
                    self._enter(stamp, LOCATING)
            return self.stage
        self._lost_since = None
        # Every stage between the present one and the candidate is satisfied; each keeps the
        # onset from which it has held without a break, and is entered once confirmed.
        for level in [level for level in self._onsets if level > candidate]:
            del self._onsets[level]
        for level in range(self.stage + 1, candidate + 1):
            onset = stamp
            earlier = located_onset if level >= LOCATED else (
                moving_onset if level == LOCATING else None)
            if earlier is not None:
                # Not before the stage below it began.
                onset = max(min(earlier, stamp), self._onsets.get(level - 1, -math.inf),
                            self.history[-1][0] if self.history else -math.inf)
            self._onsets.setdefault(level, onset)
        for level in range(self.stage + 1, candidate + 1):
            onset = self._onsets[level]
            if not has_elapsed(onset, stamp, self.config.confirm_time):
                break
            if level >= LOCATED and self.located_time is None:
                self.located_time = onset
            del self._onsets[level]
            self._enter(onset, level)
        return self.stage
