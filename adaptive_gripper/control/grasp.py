"""
The grasp executor: one grasp, tick by tick, on any :class:`GripperHardware` (no rclpy/pybullet).

The :class:`~adaptive_gripper.control.loop.DriverLoop` runs it with a
:class:`~adaptive_gripper.locating.locator.ContactLocator`, in the ROS driver and in
``adaptive-gripper simulate`` alike. It closes the jaws at a constant voltage under the driver's
current limit, with joint B locked or free as the scheme asks, until the locating source says
the part is located (on the stop S at full rank). The drive then stops closing and holds the
motor where it is (:class:`~adaptive_gripper.control.hold.PositionHold`), so that it does not
push the part off S again, and the grasp ends:

- with success once the part has been located at every sample for ``settle_time`` with the
  drive holding: the answer is true when it is given. The hold goes on after it;
- if the part leaves S for ``relocate_time`` while held, the drive closes again, up to
  ``relocate_limit`` times; one loss more ends the grasp with ERROR_PART_LOST ('lost_stop'). A
  part that stays on S short of full rank (it tipped into a wedge, a support is lost) is held
  until ``confirm_limit`` after the hold began, then ERROR_STALLED ('stalled');
- or with a named failure, after which the motor is at 0 V: no contact within reach (the stroke
  ended, stalled at its end stop, before the contact link touched the part), stalled before the
  stop (the motor stalled in contact, but the part never reached the stop), stalled with the
  jaw off the part (no clamping contact over the stall window: the part was knocked over or
  pushed out past the contact link), part lost or tipped (no contact, or no longer resting on a
  face of the guide), timeout, canceled.

Location time (Table I) runs from the contact link's first contact with the part until the part
is located (the start of the hold that was confirmed).
"""

from dataclasses import dataclass, replace
import math
from typing import Any, Optional, Union

from adaptive_gripper.control.hold import PositionHold
from adaptive_gripper.control.stall import StallDetector
from adaptive_gripper.hardware.interface import (GripperHardware, HardwareError, HardwareState,
                                                 UnsupportedCommand)
from adaptive_gripper.locating.stages import ADAPTING, CLAMPED, has_elapsed, is_located

SCHEME_BASIC = 0
SCHEME_JOINT_B_FIXED = 1
SCHEMES = {'basic': SCHEME_BASIC, 'joint_b_fixed': SCHEME_JOINT_B_FIXED}

# Error codes of the contract's Grasp result.
ERROR_NONE = 0
ERROR_INVALID_GOAL = 1
ERROR_BUSY = 2
ERROR_OUTSIDE_ADAPTIVITY_AREA = 3
ERROR_TIMEOUT = 4
ERROR_STALLED = 5
ERROR_PART_LOST = 6
ERROR_HARDWARE = 7
ERROR_CANCELED = 8
ERROR_STOPPED = 9
# The drive's own faults (a stall, a lost encoder, power loss, a stuck control tick); the
# codes above are the contract's.
ERROR_MOTOR_STALL = 10
ERROR_ENCODER_LOST = 11
ERROR_POWER_LOST = 12
ERROR_CONTROL_STUCK = 13
#: The model source: a load where the part would still be short of S (a jam, an obstacle).
ERROR_STOPPED_SHORT = 14

#: The grasp error of each kind of drive fault (HardwareState.fault_kinds); others: hardware.
FAULT_ERRORS = {'motor_stall': (ERROR_MOTOR_STALL, 'motor_stall'),
                'encoder_loss': (ERROR_ENCODER_LOST, 'encoder_lost'),
                'power_loss': (ERROR_POWER_LOST, 'power_lost'),
                'part_slip': (ERROR_PART_LOST, 'part_lost'),
                'stuck_tick': (ERROR_CONTROL_STUCK, 'control_stuck')}

# Fewer independent supports than a part resting on a face of the guide (3) means it tipped.
_RESTING_RANK = 3


def _located_now(locating: Any) -> bool:
    """Whether the sample itself says located (its observation's rule; else its stage)."""
    observation = getattr(locating, 'observation', None)
    if observation is not None:
        return bool(observation.located)
    return is_located(int(locating.stage))


def _on_stop(locating: Any) -> bool:
    """Whether the sample says the part touches the stop S (its observation; else its gap)."""
    observation = getattr(locating, 'observation', None)
    if observation is not None:
        return bool(observation.on_stop)
    return getattr(locating, 'distance_to_stop', math.nan) == 0.0


def _short_of_rank_advice(locating: Any) -> str:
    """
    Return what to check of a part on S short of full rank, from the sample's supports.

    A part whose end face left the wall (no support on it, its one free motion a slide along its
    axis, Y) is off the wall: nothing in the jaws pushes it back. Else, or when the locating
    state does not say (a message over ROS), the goal's shape and size are the likely cause.
    """
    observation = getattr(locating, 'observation', None)
    motions = getattr(observation, 'free_motions', None)
    if (observation is not None and 'wall' not in observation.support_bodies
            and getattr(motions, 'shape', None) == (1, 6) and abs(motions[0][1]) > 0.99):
        return ('the part is off the wall: its end face does not touch it and its free motion '
                'slides it along its axis, which nothing in the jaws pushes back (a turned part '
                'can slide off the wall as S squares it); open the jaws and place it again, '
                'square to S')
    return 'check the shape and size of the part in the goal'


def scheme_code(scheme: Union[str, int]) -> int:
    """Return the scheme constant for 'basic' / 'joint_b_fixed' or 0 / 1 (ValueError otherwise)."""
    if isinstance(scheme, str):
        if scheme not in SCHEMES:
            raise ValueError(f'unknown scheme {scheme!r}: expected basic or joint_b_fixed')
        return SCHEMES[scheme]
    if scheme not in SCHEMES.values():
        raise ValueError(f'unknown scheme code {scheme}: expected 0 (basic) or 1 (joint_b_fixed)')
    return int(scheme)


@dataclass(frozen=True)
class GraspConfig:
    """
    How a grasp is run and judged (SI units).

    :param close_voltage: motor voltage while closing and clamping, V
    :param current_limit: default driver current limit, A (a goal's max_current overrides it)
    :param timeout: default time limit of a grasp, s (a goal's timeout overrides it)
    :param stall_speed: the motor counts as stalled when, at its current limit, its position
        progresses slower than this on average, rad/s ...
    :param stall_time: ... over this window, s (see :class:`StallDetector`)
    :param lost_time: the part counts as lost or tipped after this long without contacts or
        without a resting face, s
    :param settle_time: the part must be located at every sample for this long, with the drive
        holding, before the grasp answers success, s
    :param hold_gain: the hold's proportional gain, V/rad (see :class:`PositionHold`)
    :param hold_advance: the hold's target lies this far past the angle of location, rad: the
        preload that keeps the part clamped
    :param hold_voltage: the hold's largest voltage, V: at a standstill the motor then draws at
        most this over its resistance (the clamping current)
    :param relocate_time: a held part off the stop S for this long makes the drive close again, s
    :param relocate_limit: how many times the drive closes again before ERROR_PART_LOST (>= 0)
    :param confirm_limit: a part held on S short of full rank for this long since the hold
        began ends the grasp (ERROR_STALLED), s
    """

    close_voltage: float = 12.0
    current_limit: float = 2.0
    timeout: float = 30.0
    stall_speed: float = 0.02
    stall_time: float = 0.3
    lost_time: float = 0.2
    settle_time: float = 0.1
    hold_gain: float = 40.0
    hold_advance: float = 0.02
    hold_voltage: float = 0.5
    relocate_time: float = 0.05
    relocate_limit: int = 2
    confirm_limit: float = 1.0

    def __post_init__(self) -> None:
        """Validate: every value positive and finite (relocate_limit a count >= 0)."""
        for name, value in self.__dict__.items():
            if name == 'relocate_limit':
                if not (isinstance(value, int) and 0 <= value <= 100):
                    raise ValueError(f'grasp parameter relocate_limit must be a count within '
                                     f'[0, 100], got {value!r}')
            elif not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
                raise ValueError(f'grasp parameter {name} must be positive, got {value!r}')


@dataclass(frozen=True)
class GraspStatus:
    """
    Where a grasp stands.

    :param active: the grasp is running
    :param done: it has ended (success or failure)
    :param success: it ended located
    :param error_code: one of the ERROR_* constants (the contract's)
    :param error: short failure name ('' on success): 'no_contact', 'stalled', 'part_lost',
        'tipped', 'lost_stop', 'stopped_short', 'timeout', 'canceled', 'hardware',
        'motor_stall', 'encoder_lost', 'power_lost', 'control_stuck'
    :param message: what happened, in words
    :param elapsed: time since start, s
    :param location_time: first contact of the contact link until located, s (None before)
    :param stage: the last locating stage seen
    :param relocations: how many times the drive closed again after the part left S
    """

    active: bool = False
    done: bool = False
    success: bool = False
    error_code: int = ERROR_NONE
    error: str = ''
    message: str = ''
    elapsed: float = 0.0
    location_time: Optional[float] = None
    stage: int = 0
    relocations: int = 0


class GraspController:
    """Run one grasp at a time on a hardware backend; call :meth:`tick` every control cycle."""

    def __init__(self, hardware: GripperHardware, config: 'GraspConfig | None' = None) -> None:
        """Drive ``hardware`` with ``config`` (None: the defaults)."""
        self.hardware = hardware
        self.config = config or GraspConfig()
        self.status = GraspStatus()
        self._reset_tracking()

    def _reset_tracking(self) -> None:
        self._start = 0.0
        self._timeout = self.config.timeout
        self._contact_time: Optional[float] = None
        self._located_since: Optional[float] = None
        self._off_stop_since: Optional[float] = None
        self._lost_since: Optional[float] = None
        #: When the sensed contacts last had a clamping surface on the part (None: not yet,
        #: or a locating state that does not say).
        self._clamp_seen: Optional[float] = None
        #: The drive's hold once the part is located (None: closing).
        self.hold: Optional[PositionHold] = None
        self._hold_start = 0.0
        self._relocations = 0
        self.stall = StallDetector(self.config.stall_time, self.config.stall_speed)

    @property
    def timeout(self) -> float:
        """Return the time limit of the present (or last) grasp in s."""
        return self._timeout

    @property
    def active(self) -> bool:
        """Whether a grasp is running."""
        return self.status.active

    def start(self, scheme: Union[str, int] = SCHEME_BASIC, max_current: float = 0.0,
              timeout: float = 0.0, stamp: 'float | None' = None) -> GraspStatus:
        """
        Begin a grasp: set the current limit and joint B, and start closing.

        :param scheme: 'basic' / 'joint_b_fixed' or SCHEME_BASIC / SCHEME_JOINT_B_FIXED
        :param max_current: driver current limit in A (0: the configured default)
        :param timeout: time limit in s (0: the configured default)
        :param stamp: the hardware time now in s (None: read from the hardware)
        :return: the status (active)
        :raises ValueError: bad scheme, current or timeout, joint B on a design without one,
            or a grasp already running; nothing is commanded then
        """
        if self.status.active:
            raise ValueError('a grasp is already running')
        code = scheme_code(scheme)
        limit = float(max_current) if max_current else self.config.current_limit
        duration = float(timeout) if timeout else self.config.timeout
        if not (math.isfinite(limit) and limit > 0):
            raise ValueError(f'max_current must be positive, got {max_current}')
        if not (math.isfinite(duration) and duration > 0):
            raise ValueError(f'timeout must be positive, got {timeout}')
        # What the drive says it can do is checked before anything is commanded.
        capabilities = getattr(self.hardware, 'capabilities', None)
        if capabilities is not None:
            if code == SCHEME_JOINT_B_FIXED and not capabilities.joint_b_lock:
                raise ValueError('scheme joint_b_fixed needs joint B: this gripper cannot '
                                 'lock one')
            if not capabilities.min_current <= limit <= capabilities.max_current:
                raise ValueError(f'max_current {limit} A refused: the drive takes '
                                 f'{capabilities.min_current:g} to '
                                 f'{capabilities.max_current:g} A')
        try:
            self.hardware.set_current_limit(limit)
        except (HardwareError, ValueError) as exc:
            raise ValueError(f'max_current {limit} A refused: {exc}') from None
        try:
            self.hardware.set_joint_b_locked(code == SCHEME_JOINT_B_FIXED)
        except UnsupportedCommand as exc:
            if code == SCHEME_JOINT_B_FIXED:
                raise ValueError(f'scheme joint_b_fixed needs joint B: {exc}') from None
        self._reset_tracking()
        self._start = self.hardware.state.stamp if stamp is None else float(stamp)
        self._timeout = duration
        self.hardware.set_voltage(self.config.close_voltage)
        self.status = GraspStatus(active=True, message='closing')
        return self.status

    def _start_hold(self, stamp: float, position: float) -> None:
        """Stop closing: hold the motor at ``position`` (rad) from ``stamp`` (s) on."""
        config = self.config
        self.hold = PositionHold(position + config.hold_advance, config.hold_gain,
                                 min(config.hold_voltage, config.close_voltage))
        self._hold_start = stamp
        self._located_since = stamp
        self._off_stop_since = None
        self.hardware.set_voltage(self.hold.voltage(position))

    def _hold_tick(self, stamp: float, state: HardwareState, locating: Any) -> bool:
        """
        One tick of the hold before the answer: confirm the location, or close again.

        :return: whether the grasp ended in this tick
        """
        config = self.config
        self.hardware.set_voltage(self.hold.voltage(state.motor.position))
        if _located_now(locating):
            self._off_stop_since = None
            if self._located_since is None:
                self._located_since = stamp
            if has_elapsed(self._located_since, stamp, config.settle_time):
                self._succeed(int(locating.stage))
                return True
            return False
        self._located_since = None
        if _on_stop(locating):
            # On S, a support short of full rank (a wedge, a lost wall contact): closing again
            # would push it off; the hold waits for the rank, up to confirm_limit.
            self._off_stop_since = None
            if has_elapsed(self._hold_start, stamp, config.confirm_limit):
                self._fail(stamp, ERROR_STALLED, 'stalled',
                           f'on the stop S but not located: the supports leave '
                           f'{6 - int(locating.rank)} free motion(s) for '
                           f'{config.confirm_limit:g} s; ' + _short_of_rank_advice(locating))
                return True
            return False
        if self._off_stop_since is None:
            self._off_stop_since = stamp
        if not has_elapsed(self._off_stop_since, stamp, config.relocate_time):
            return False
        if self._relocations >= config.relocate_limit:
            self._fail(stamp, ERROR_PART_LOST, 'lost_stop',
                       f'the part reached the stop S but did not stay there (left it '
                       f'{self._relocations + 1} time(s) while held); check the part and its '
                       'placement, or reset and retry')
            return True
        # Close again: the part left S while the drive held.
        self._relocations += 1
        self.hold = None
        self.stall.reset()
        self.hardware.set_voltage(config.close_voltage)
        self.status = replace(self.status, relocations=self._relocations)
        return False

    def _succeed(self, stage: int) -> None:
        location_time = self._hold_start - self._contact_time
        again = (f' (the drive closed again {self._relocations} time(s) after the part left S)'
                 if self._relocations else '')
        self.status = replace(
            self.status, active=False, done=True, success=True, location_time=location_time,
            relocations=self._relocations,
            message=f'located on the stop {location_time:.3f} s after the first contact'
                    + (' and clamped' if stage == CLAMPED else '') + again)

    def cancel(self, stamp: float, reason: str = 'canceled',
               code: int = ERROR_CANCELED) -> GraspStatus:
        """Abort the running grasp (motor to 0 V) with ``code`` and ``reason``."""
        if self.status.active:
            self._fail(stamp, code, 'canceled' if code == ERROR_CANCELED else 'stopped', reason)
        return self.status

    def _fail_stopped_short(self, stamp: float, locating: Any) -> None:
        """End the grasp: the source felt the part stop short of S (its gap as estimated)."""
        gap = float(getattr(locating, 'distance_to_stop', math.nan))
        where = f'about {gap * 1e3:.0f} mm' if math.isfinite(gap) else 'some way'
        self._fail(stamp, ERROR_STOPPED_SHORT, 'stopped_short',
                   f'stopped short of the stop S: the motor felt a load where the part would '
                   f'still be {where} from S (a jam, or another part than the goal says); '
                   'check the part and its placement')

    def _jaw_left_part(self, stamp: float, locating: Any) -> bool:
        """
        Whether the sensed contacts had no clamping surface on the part over the stall window.

        A stall with the jaw off the part pushes nothing: the part left the jaws (False when
        the locating state does not say what touches the part, a message over ROS).
        """
        observation = getattr(locating, 'observation', None)
        return (observation is not None and self._clamp_seen is not None
                and has_elapsed(self._clamp_seen, stamp, self.config.stall_time))

    def _fail(self, stamp: float, code: int, error: str, message: str) -> None:
        self.hardware.set_voltage(0.0)
        self.status = replace(self.status, active=False, done=True, success=False,
                              error_code=code, error=error, message=message,
                              elapsed=stamp - self._start)

    def tick(self, state: HardwareState, locating: Any) -> GraspStatus:
        """
        Advance the grasp by one control cycle.

        :param state: the hardware state now
        :param locating: the locating state now (a LocatingState message or a
            :class:`~adaptive_gripper.locating.locator.LocatingSnapshot`): its ``stage``,
            ``rank`` and ``contact_count`` are read
        :return: the status after this cycle
        """
        if not self.status.active:
            return self.status
        config = self.config
        stamp = state.stamp
        stage = int(locating.stage)
        self.status = replace(self.status, elapsed=stamp - self._start, stage=stage)
        if state.faults:
            kinds = state.fault_kinds or ('drive',)
            code, error = FAULT_ERRORS.get(kinds[0], (ERROR_HARDWARE, 'hardware'))
            self._fail(stamp, code, error, 'hardware fault: ' + '; '.join(state.faults)
                       + '; motor at 0 V: clear it with reset and retry')
            return self.status
        if stage >= ADAPTING and self._contact_time is None:
            self._contact_time = stamp
        observation = getattr(locating, 'observation', None)
        if observation is not None and observation.clamp_touching:
            self._clamp_seen = stamp
        if self.hold is None:
            if is_located(stage) and _located_now(locating):
                self._start_hold(stamp, state.motor.position)
        elif self._hold_tick(stamp, state, locating):
            return self.status
        if self.hold is None and self.stall.update(stamp, state.motor):
            if self._contact_time is None:
                self._fail(stamp, ERROR_OUTSIDE_ADAPTIVITY_AREA, 'no_contact',
                           'no contact within reach: the jaw closed to its end stop without '
                           'touching the part; check the part size and its position')
            elif getattr(locating, 'evidence', '') == 'stopped_short':
                self._fail_stopped_short(stamp, locating)
            elif getattr(locating, 'evidence', '') == 'other_part':
                self._fail(stamp, ERROR_STALLED, 'stalled',
                           "stalled with a part on the stop S that is not the goal's: the "
                           'switch at S closed where the part the goal names, touched where it '
                           'was, could not be on S; check that the goal names the part held')
            elif (getattr(locating, 'source', 'contacts') == 'model'
                  and getattr(locating, 'distance_to_stop', math.nan) == 0.0):
                # The model has the part on S but not at full rank: it meets S above its
                # resting face and may have turned about it, which the motor cannot see.
                self._fail(stamp, ERROR_STALLED, 'stalled',
                           f'stalled on the stop S ({getattr(locating, "evidence", "")}) with '
                           'its full rank unconfirmed: the part meets S above its resting face '
                           'and can turn about that contact with its face off the guide, which '
                           'the motor and a switch at S cannot see (unconfirmed); check the '
                           'part, or grasp it where a contact sensor sees its supports')
            elif getattr(locating, 'source', 'contacts') == 'model':
                # The motor alone cannot tell a part on S from one stopped short of it, or one
                # pushed off S again, by a stall at the end of its stroke.
                ended = getattr(locating, 'evidence', '') == 'stroke_end'
                self._fail(stamp, ERROR_STALLED, 'stalled',
                           'stalled in contact with no sign of the stop S: '
                           + ('the drive stalled at the end of its stroke with no load event '
                              'and no switch that confirms S, ' if ended else
                              'no load event agreed with the gap predicted from the first '
                              'contact, ')
                           + 'so the model cannot say where the part is (unconfirmed); grasp '
                           'with joint B locked, fit the switch at S, or check the part')
            elif getattr(locating, 'distance_to_stop', math.nan) == 0.0:
                self._fail(stamp, ERROR_STALLED, 'stalled',
                           f'stalled on the stop S but not located: the supports leave '
                           f'{6 - int(locating.rank)} free motion(s); '
                           + _short_of_rank_advice(locating))
            elif self._jaw_left_part(stamp, locating):
                self._fail(stamp, ERROR_STALLED, 'stalled',
                           'stalled with the jaw off the part: the contact link no longer '
                           'touches it (it was knocked over or pushed out past the link after '
                           'the first contact) and it is not on the stop S; open the jaws and '
                           'place the part again')
            else:
                self._fail(stamp, ERROR_STALLED, 'stalled',
                           'stalled before the stop: the motor stalled in contact but the part '
                           'did not reach the stop S; raise max_current or check friction')
            return self.status
        if self._contact_time is not None:
            lost = int(locating.contact_count) == 0
            tipped = not lost and int(locating.rank) < _RESTING_RANK
            if lost or tipped:
                self._lost_since = self._lost_since if self._lost_since is not None else stamp
                if has_elapsed(self._lost_since, stamp, config.lost_time):
                    self._fail(stamp, ERROR_PART_LOST, 'part_lost' if lost else 'tipped',
                               'part lost: no contact with the part any more' if lost else
                               'part tipped: it no longer rests on a face of the guide')
                    return self.status
            else:
                self._lost_since = None
        if has_elapsed(self._start, stamp, self._timeout):
            if getattr(locating, 'evidence', '') == 'stopped_short':
                self._fail_stopped_short(stamp, locating)
                return self.status
            self._fail(stamp, ERROR_TIMEOUT, 'timeout',
                       f'timeout: not located within {self._timeout:g} s; raise the timeout or '
                       'check the part and the current limit')
        return self.status
