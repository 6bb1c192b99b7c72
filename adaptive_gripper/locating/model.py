"""
The sensorless locating-state estimator (source 'model'): the stages and the rank from the motor.

Pure: no rclpy, no pybullet. The inputs are what a real drive measures (the motor's encoder
angle, its current, whether joint B is locked, the time; see :meth:`ModelLocator.step`), what
the goal says (the part's shape and size) and the gripper's own design: the linkage's points
and the rubber plate of contact link 6 (the design file ``config/design/adaptive.yaml``, the
one the simulated mechanism is built from) and the drive's free-running current, recorded once
without a part (``config/sensorless.yaml``, see :mod:`adaptive_gripper.experiments.sensorless`).
No contact, no part pose, no simulator state reaches it. The tuning named below
(``contact_current``, ...) is :class:`~adaptive_gripper.locating.model_tuning.ModelConfig`.

How (docs/sim/sensorless.md gives the why and the limits):

- **First contact**: the current rises above the free-running current at that motor angle by
  ``contact_current`` for ``contact_time`` (the springs of the class-IV group then carry a load).
  The kinematics of the linkage with the contour at rest (it is unloaded until that instant)
  place the rubber plate at the contact angle; the part of the goal's section touching it
  there lies at the gap :meth:`LinkageGeometry.touch_gap`: the estimate of the initial a.
- **Stage 2**: the part is dragged toward the stop S. Its predicted gap is the initial one less
  the travel of the contour (of pin E along the guide) times the scheme's travel ratio (1.2
  with joint B locked: the contour is carried by the parallelogram and conforms to the part;
  0.6 with joint B free: the group lags behind link 3).
- **On the stop**: a step of the current above its recent level (``stop_current``), or the
  drive at its current limit, while the predicted gap is within the bounds the scheme's
  travel ratios allow (``travel_ratios``, ``gap_tolerance``). A step or a stall outside those
  bounds is not the part on the stop (a jam, a wrong size in the goal): the model stays in
  LOCATING and the grasp ends by its stall rule with a named error, never located. The
  residual between the predicted and the measured stop angle is the estimate's confidence
  (:attr:`ModelLocator.residual`, in the snapshot's ``model_residual``).

From the estimated gap the model places the supports of the paper's scheme: the guide under
the part's lowest face, the wall at its end face, the contact link at its top and the stop S
once felt. **What the motor cannot confirm it does not place**: a part that meets S above its
resting face (its nearest point to S higher than ``PIVOT_HEIGHT`` over the guide, its outline
receding from S below it: the pentagon P) can turn about that contact, its face lifting off
the guide, at the same load step as a part seated flat (measured: P with joint B locked tilted
10 deg at a residual of -0.039 rad, inside the triangles' -0.055 to -0.001); neither the
current nor a switch at S sees the tilt. On S such a part keeps only the guide's end under S:
rank 5, the turn in the section's plane free, never LOCATED (the grasp ends ``stalled``, "full
rank unconfirmed"); the theory library gives the rank, the free motions and the reactions
(:class:`~adaptive_gripper.locating.observer.ContactObserver` on those placed supports), and
the same :class:`~adaptive_gripper.locating.stages.StageMachine` as the contact source gives
the stage.
"""

from bisect import bisect_right
from collections import deque
from dataclasses import replace
import math
from typing import Any, Optional, Sequence

from adaptive_gripper.hardware.interface import Contact, contact_array
from adaptive_gripper.locating.linkage import check_part, LinkageGeometry, part_outline
from adaptive_gripper.locating.locator import (LocatingSnapshot, part_symmetry, resting_face,
                                               snapshot_of)
from adaptive_gripper.locating.model_tuning import ModelConfig, SCHEME_OF_LOCK
from adaptive_gripper.locating.observer import ContactObserver, Observation, ObserverConfig
from adaptive_gripper.locating.stages import StageConfig, StageMachine
from adaptive_gripper.parts import PartSpec
import numpy as np
from numpy.typing import NDArray


#: Samples kept to find where a load or a current step began to rise (32 ms at 250 Hz).
RISE_SAMPLES = 8

#: A part whose nearest point to S lies higher than this above its resting face can turn about
#: its contact with S (m); see the module's docstring.
PIVOT_HEIGHT = 0.001


def pivot_height(outline: NDArray[np.float64], round_part: bool) -> float:
    """
    Return how high above its resting face a part meets S, m (0 for a round part).

    The lowest of the outline's points nearest S (a face flush with S touches it down to the
    guide: 0).
    """
    if round_part:
        return 0.0
    nearest = outline[outline[:, 0] <= outline[:, 0].min() + 1e-6]
    return float(nearest[:, 1].min() - outline[:, 1].min())


def _rise_start(samples: Sequence[tuple[float, float]], least: float) -> Optional[float]:
    """
    Return the stamp where the rise that ends at the last of ``samples`` began.

    ``samples``: (stamp, value) in time order; the rise is the run of samples up to the last,
    each more than ``least`` above its predecessor, and it began at the run's first sample (the
    last one when it did not rise); None if there are none.
    """
    if not samples:
        return None
    values = list(samples)
    k = len(values) - 1
    while k > 0 and values[k][1] - values[k - 1][1] > least:
        k -= 1
    return values[min(k + 1, len(values) - 1)][0]


class _Table:
    """Piecewise-linear lookup in plain floats (np.interp costs more on a scalar)."""

    def __init__(self, rows: Sequence[tuple[float, float]]) -> None:
        self.x = [float(a) for a, _ in rows]
        self.y = [float(b) for _, b in rows]

    def __call__(self, x: float) -> float:
        if not self.x:
            return 0.0
        k = bisect_right(self.x, x)
        if k == 0:
            return self.y[0]
        if k == len(self.x):
            return self.y[-1]
        x0, x1, y0, y1 = self.x[k - 1], self.x[k], self.y[k - 1], self.y[k]
        return y0 + (y1 - y0) * (x - x0) / (x1 - x0)


def placed_supports(outline: NDArray[np.float64], length: float, gap: float, on_stop: bool,
                    clamp: 'tuple[NDArray[np.float64], NDArray[np.float64]] | None',
                    face_confirmed: bool = True) -> NDArray[np.void]:
    """
    Return the supports the model places for a part at gap ``gap``, as contacts (gripper frame).

    The guide under the lowest face (its ends, at both end faces of the part; only the end
    nearer S unless ``face_confirmed``), the wall under the end face (two points across it),
    the stop S at the part's nearest point when ``on_stop``, and the contact link's push
    ``clamp`` (point [x, z], unit direction [x, z]); one array of
    :data:`~adaptive_gripper.hardware.interface.CONTACT_DTYPE`.
    """
    height = float(outline[:, 1].max())
    contacts = []
    ends = sorted(set(resting_face(outline)))
    for u in (ends if face_confirmed else ends[:1]):
        for y in (0.0, length):
            contacts.append(Contact('guide', np.array([gap + u, y, 0.0]),
                                    np.array([0.0, 0.0, 1.0]), 1.0))
    left, right = float(outline[:, 0].min()), float(outline[:, 0].max())
    for u in (left + 0.25 * (right - left), left + 0.75 * (right - left)):
        contacts.append(Contact('wall', np.array([gap + u, 0.0, height / 3]),
                                np.array([0.0, 1.0, 0.0]), 1.0))
    if on_stop:
        front = outline[np.argmin(outline[:, 0])]
        contacts.append(Contact('stop', np.array([0.0, length / 2, float(front[1])]),
                                np.array([1.0, 0.0, 0.0]), 1.0))
    if clamp is not None:
        point, direction = clamp
        contacts.append(Contact('contact_link', np.array([point[0], length / 2, point[1]]),
                                np.array([direction[0], 0.0, direction[1]]), 1.0))
    return contact_array(contacts)


class ModelLocator:
    """Follow the locating process of one grasp from the motor alone (source 'model')."""

    #: The source its snapshots name.
    source = 'model'

    def __init__(self, config: 'ModelConfig | None' = None,
                 stage_config: 'StageConfig | None' = None,
                 geometry: 'LinkageGeometry | None' = None,
                 observer_config: 'ObserverConfig | None' = None,
                 current_resolution: float = 0.0) -> None:
        """
        Create the model (None: the packaged tuning, calibration and geometry).

        :param current_resolution: the drive's current resolution, A (its capabilities'): every
            current threshold of the tuning is at least this
        """
        self.config = config or ModelConfig.from_file()
        self.geometry = geometry or LinkageGeometry.from_config()
        self.machine = StageMachine(stage_config)
        self.observer = ContactObserver(observer_config)
        if not (math.isfinite(current_resolution) and current_resolution >= 0):
            raise ValueError(f'current_resolution must be >= 0 A, got {current_resolution}')
        #: The drive's current resolution, A: the floor of the current thresholds.
        self.current_resolution = float(current_resolution)
        floor = self.current_resolution
        self._contact_current = {scheme: max(value, floor)
                                 for scheme, value in self.config.contact_current.items()}
        self._stop_current = {scheme: max(value, floor)
                              for scheme, value in self.config.stop_current.items()}
        self._free = {scheme: _Table(rows) for scheme, rows in self.config.free_current.items()}
        self._free_start = {scheme: _Table(rows)
                            for scheme, rows in self.config.free_start.items()}
        self._free_level = {scheme: float(np.median(table.y))
                            for scheme, table in self._free.items() if table.y}
        self._reset(None)

    def _reset(self, part: 'PartSpec | None') -> None:
        self.part = part
        self._outline = part_outline(part) if part is not None else None
        self._symmetry = part_symmetry(part)
        #: How high above its resting face the goal's part meets S, m (see PIVOT_HEIGHT).
        self.pivot_height = (pivot_height(self._outline, self._symmetry is not None)
                             if self._outline is not None else 0.0)
        self._start = 0.0
        self._load_since: Optional[float] = None
        # Since when the load read for contact has stayed above half its threshold (None: not).
        self._half_since: Optional[float] = None
        self._load_seen = 0.0
        self._load_angle = 0.0
        self._load_stamp = 0.0
        self._start_angle: Optional[float] = None
        # The stamp of the stroke's first sample (None before it).
        self._first_stamp: Optional[float] = None
        # The recent samples read for contact (stamp, load A) and after it (stamp, current A):
        # where a load or a step was read, they say where it began to rise.
        self._loads: deque = deque(maxlen=RISE_SAMPLES)
        self._currents: deque = deque(maxlen=RISE_SAMPLES)
        self._read = False
        self._previous_current = math.inf
        self.contact_angle: Optional[float] = None
        #: When the first contact began, s (None before it is known).
        self.contact_onset: Optional[float] = None
        #: Since when the part is taken as dragged toward S: the sample the contact angle was
        #: read on, s (None before the contact is known).
        self.moving_onset: Optional[float] = None
        #: Estimated initial gap a, m (None before contact).
        self.initial_gap: Optional[float] = None
        self._contact_x = 0.0
        #: The motor angle at which the part was found on S, rad (None: not found).
        self.stop_angle: Optional[float] = None
        #: Measured minus predicted stop angle, rad (nan before the stop is felt).
        self.residual = math.nan
        #: Why a load was not taken as the part on the stop ('' when nothing was refused).
        self.refusal = ''
        #: What says where the part is now (``LocatingSnapshot.evidence``): '' (nothing yet),
        #: 'load_step' (a load event where the part, by its first contact, reaches S),
        #: 'stop_switch' (the switch at S is closed), 'stopped_short' (a load event where the
        #: part would still be short of S: its gap held as estimated), 'stroke_end' (the drive
        #: stalled at the end of its stroke with nothing that confirms S: not located),
        #: 'other_part' (the switch at S closed where the goal's part could not be on S).
        self.evidence = ''
        #: The predicted gap at the load refused as short of S, m (nan: none).
        self.short_gap = math.nan
        # Since when the current has risen above its recent level (None: it has not), and when
        # the evidence of the stop began (None: not found, or at the sample it was found).
        self._rise_since: Optional[float] = None
        # A load event came while the switch at S was open (not short of S): the part was
        # pressed on before the switch closed.
        self._pressed = False
        # Since when the switch at S has been closed (None: open, or no switch).
        self._switch_since: Optional[float] = None
        self._stop_onset: Optional[float] = None
        self._level: Optional[float] = None
        self._last_stamp: Optional[float] = None
        self._cache: dict = {}

    def start(self, stamp: float, part: 'PartSpec | None' = None) -> None:
        """
        Begin following a grasp at ``stamp`` (s) of the goal's ``part`` (shape and size).

        :raises ValueError: no part (the model needs the goal's size), or one that the geometry
            cannot hold (:func:`check_part`); nothing has moved then
        """
        if part is None:
            raise ValueError('the model source needs the part of the goal (its shape and size)')
        check_part(self.geometry, part)
        self._reset(part)
        self._start = float(stamp)
        self.machine.start(stamp)

    def step(self, state: Any) -> LocatingSnapshot:
        """
        Advance by one control sample (what the driver loop calls).

        :param state: a :class:`~adaptive_gripper.hardware.interface.HardwareState`; this
            source reads its ``stamp``, ``motor`` (position, current, limiting),
            ``joint_b_locked`` and, where the drive has one, ``stop_switch``; never its
            contacts or joints
        """
        motor = state.motor
        return self.update(state.stamp, motor.position, motor.current, bool(motor.limiting),
                           bool(state.joint_b_locked), getattr(state, 'stop_switch', None))

    def update(self, stamp: float, angle: float, current: float, limiting: bool,
               locked: bool, stop_switch: 'bool | None' = None) -> LocatingSnapshot:
        """
        Advance by one sample of the drive.

        :param stamp: time, s
        :param angle: motor output angle (encoder), rad (0 open, positive closing)
        :param current: motor current, A
        :param limiting: the driver's current limiter is active
        :param locked: joint B is locked (scheme joint_b_fixed)
        :param stop_switch: the switch at S is closed (None: the drive has none)
        """
        if self._outline is None:
            raise RuntimeError('ModelLocator.update before start(stamp, part)')
        scheme = SCHEME_OF_LOCK[locked]
        config = self.config
        if self._start_angle is None:
            # Where the stroke began: a real gripper need not start fully open.
            self._start_angle = angle
            self._first_stamp = float(stamp)
        dt = stamp - self._last_stamp if self._last_stamp is not None else 0.0
        self._last_stamp = stamp
        if self.contact_angle is None:
            self._watch_contact(stamp, angle, current, limiting, scheme)
        gap = math.nan
        if self.contact_angle is None and stop_switch:
            # On S before a load was read (the part lay near S): the switch says where it is.
            self._found(angle, math.nan, 'stop_switch')
        if self.contact_angle is not None and self.stop_angle is None:
            predicted, least, most = self._gaps(angle, scheme)
            gap = max(predicted, 0.0)
            level = self._level if self._level is not None else current
            self._currents.append((stamp, current))
            # Where the empty linkage itself draws more (its joints reach their ranges near the
            # end of the stroke: 0.16 to 0.8 A with joint B locked) a step is no sign of the part.
            stepped = (current - level >= self._stop_current[scheme]
                       and not self._linkage_loads(scheme, stamp, angle))
            at_end = angle >= self.geometry.motor_range[1] - config.end_margin
            loaded = stepped or (limiting and not at_end)
            if current - level >= self._stop_current[scheme] / 2:
                # Half a step above the level: the step has begun.
                self._rise_since = stamp if self._rise_since is None else self._rise_since
            else:
                self._rise_since = None
            # In a scheme whose stop is a current step (joint B locked) the switch closes as the
            # part touches S, and the step comes as the contour presses it on: the switch says
            # the part is on S, the step (or a stall, or a load the open switch refused just
            # before) confirms it is seated there, since the switch closed.
            # A part that rests on S with no step (a cylinder the plate rolls on) is seated
            # once the switch has stayed closed for ``seat_time``, since it closed.
            if not stop_switch:
                self._switch_since = None
            elif self._switch_since is None:
                self._switch_since = stamp
            waited = (self._switch_since is not None
                      and stamp - self._switch_since >= config.seat_time - 1e-9)
            seated = (not math.isfinite(self._stop_current[scheme]) or loaded or limiting
                      or self._pressed or waited)
            if stop_switch and seated:
                self._switch_event(angle, predicted, least, most, scheme)
                if self.stop_angle is not None:
                    # On S since the switch closed (the contact source's supports reach full
                    # rank as the part touches S, not when the contour presses it on).
                    self._stop_onset = self._switch_since
            elif loaded and not stop_switch:
                self._load_event(angle, predicted, least, most, scheme,
                                 switch_open=stop_switch is not None)
                self._pressed = stop_switch is not None and self.evidence != 'stopped_short'
            elif limiting and not self.evidence:
                self.evidence = 'stroke_end'
                self.refusal = (f'the drive stalled at the end of its stroke ({angle:.3f} rad) '
                                'with no load event and no switch that confirms S: no sign of '
                                'the part on the stop S')
            weight = min(1.0, dt / config.level_time) if dt > 0 else 1.0
            self._level = level + weight * (current - level)
        on_stop = self.stop_angle is not None
        if on_stop:
            gap = 0.0
            if stop_switch is not None and not stop_switch:
                # The switch opened again: the part left S, by how much nothing says.
                on_stop, gap, self.evidence = False, math.nan, ''
            elif self.evidence == '':
                self.evidence = 'stop_switch'
        elif self.evidence == 'stopped_short':
            # The part stopped there: its gap stays what it was at the load.
            gap = self.short_gap
        elif self.evidence in ('stroke_end', 'other_part'):
            # On S, short of it or pushed off again, or another part: nothing says its gap.
            gap = math.nan
        observation = self._observation(gap, on_stop, angle)
        stage = self.machine.update(stamp, observation, contact_onset=self.contact_onset,
                                    located_onset=self._stop_onset if on_stop else None,
                                    moving_onset=self.moving_onset)
        return snapshot_of(stamp, stage, observation, 'model', self.residual, self.evidence)

    def _found(self, angle: float, residual: float, evidence: str) -> None:
        """Take the part as on S at ``angle`` (rad) by ``evidence``."""
        self.stop_angle = angle
        self.residual = residual
        self.evidence = evidence
        self.refusal = ''

    def _switch_event(self, angle: float, predicted: float, least: float, most: float,
                      scheme: str) -> None:
        """
        Judge the switch at S closing at ``angle``: the part on S if it agrees with the goal.

        A part is on S; it is the goal's part when the gap predicted from its first contact has
        reached 0 there, as for a load event. Where it could not have (the part touched the
        plate at an angle where a part of the goal's size would still be far from S, or would
        have passed it long ago), the gripper holds another part than the goal names.
        """
        residual = self._angle_residual(predicted, angle, scheme)
        low, high = self.config.residual_window[scheme]
        if self._plausible(least, most) and low <= residual <= high:
            self._found(angle, residual, 'stop_switch')
            return
        self.residual = residual
        self.evidence = 'other_part'
        self.refusal = (f'the switch at S closed at {angle:.3f} rad, where a part of the goal '
                        f'would be {least * 1e3:.1f} to {most * 1e3:.1f} mm from the stop: '
                        'a part is on S, but not the one the goal names')

    def _load_event(self, angle: float, predicted: float, least: float, most: float,
                    scheme: str, switch_open: bool) -> None:
        """
        Judge a load event (a current step, or a stall short of the stroke's end) at ``angle``.

        It is the part on S when the gap predicted from the first contact has reached 0 there
        (the range of the travel ratios includes 0, within ``gap_tolerance``) and the measured
        stop angle lies within ``residual_window`` of the predicted one, and no switch at S
        says otherwise. A load where even the fastest ratio leaves the part short of S is the
        part stopped short (a jam, an obstacle): its gap is held as estimated.
        """
        tolerance = self.config.gap_tolerance
        residual = self._angle_residual(predicted, angle, scheme)
        low, high = self.config.residual_window[scheme]
        if not switch_open and self._plausible(least, most) and low <= residual <= high:
            self._found(angle, residual, 'load_step')
            # The step began where the current began the rise that made it.
            self._stop_onset = self._step_onset(scheme)
            return
        if least > tolerance:
            self.evidence, self.short_gap = 'stopped_short', max(predicted, 0.0)
            self.refusal = (f'a load at {angle:.3f} rad where a part of the goal would still be '
                            f'{least * 1e3:.1f} to {most * 1e3:.1f} mm short of the stop S: '
                            'stopped short (a jam, an obstacle, or another part)')
        else:
            # Not short of S: a part thought stopped short has moved on since.
            self.evidence, self.short_gap = '', math.nan
            if switch_open:
                why = 'the switch at S is open'
            elif not self._plausible(least, most):
                why = (f'a part of the goal would be {least * 1e3:.1f} to {most * 1e3:.1f} mm '
                       'from the stop')
            else:
                why = (f'its angle is {residual:+.3f} rad from the one predicted from the '
                       'first contact')
            self.refusal = (f'a load at {angle:.3f} rad that is not the part on the stop S: '
                            f'{why} (a jam or another part)')

    def free_current(self, scheme: str, elapsed: float, angle: float) -> float:
        """
        Return the drive's free-running current, A.

        By the time since the start of the stroke during its start transient (``free_start``),
        then by the motor angle (``free_current``).
        """
        start = self._free_start.get(scheme)
        if start is not None and start.x and elapsed <= start.x[-1]:
            return start(elapsed)
        free = self._free.get(scheme)
        return free(angle) if free is not None else 0.0

    def _linkage_loads(self, scheme: str, stamp: float, angle: float) -> bool:
        """Whether the empty linkage draws ``knee`` times its median free-running current here."""
        free = self.free_current(scheme, stamp - self._start, angle)
        return free > self.config.knee * self._free_level.get(scheme, math.inf)

    def _watch_contact(self, stamp: float, angle: float, current: float, limiting: bool,
                       scheme: str) -> None:
        """
        First contact: the current above the free-running current for ``contact_time``.

        The current says nothing while the drive accelerates at its limit at the start, nor
        while that transient still decays (the current falling by more than the contact
        threshold from one sample to the next). The load must last ``contact_time`` from the
        sample it was first read on. The contact began where that load began to rise (see
        :func:`_rise_start`, or where it last rose above half the threshold and stayed, if
        earlier); when the very first sample read shows it, the plate was on the part before:
        the contact is dated to the stroke's first sample and placed at the angle the stroke
        began at.
        """
        config = self.config
        elapsed = stamp - self._start
        previous, self._previous_current = self._previous_current, current
        if elapsed < config.blank_time - 1e-9 or (limiting and not self._read):
            return
        if not self._read and current < previous - self._contact_current[scheme]:
            # The start transient is still decaying. On a real line the encoder and the
            # current of one sample are read milliseconds apart, so while the current falls
            # this fast no table can say what it should be: wait until it levels off.
            return
        if angle >= self.geometry.motor_range[1] - config.end_margin:
            return
        free = self.free_current(scheme, elapsed, angle)
        threshold = self._contact_current[scheme]
        step = self.current_resolution
        if step > 0:
            # The drive reads the current in steps: compare with the free-running current as it
            # would read it, so that one step above it is one step of load.
            free = round(free / step) * step
        if self._read and self._linkage_loads(scheme, stamp, angle):
            # The empty linkage loads the drive itself here: a load is no sign of the part.
            return
        first = not self._read
        self._read = True
        load = current - free
        self._loads.append((stamp, load))
        if load < threshold / 2:
            self._half_since = None
        elif self._half_since is None:
            self._half_since = stamp
        if load < threshold:
            self._load_since = None
            return
        if self._load_since is None:
            # Read on the stroke's first sample read: the plate was on the part from its first
            # sample (the earliest any source can see it); else where the load began its rise,
            # or, if earlier, where it last rose above half the threshold and stayed there.
            rise = _rise_start(self._loads, threshold / 4)
            self._load_since = (self._first_stamp if first else
                                min(rise, self._half_since) if self._half_since is not None
                                else rise)
            self._load_seen = stamp
            self._load_angle = self._start_angle if first else angle
            self._load_stamp = self._first_stamp if first else float(stamp)
        if stamp - self._load_seen >= config.contact_time - 1e-9:
            self.contact_angle = self._load_angle
            self.contact_onset = self._load_since
            # The part is dragged from the contact angle on (Stage 2): it has moved since the
            # sample that angle was read on.
            self.moving_onset = self._load_stamp
            gap = self.geometry.touch_gap(self._load_angle, self._outline)
            self.initial_gap = gap
            self._contact_x = float(self.geometry.carrier(self._load_angle)[0])

    def _step_onset(self, scheme: str) -> Optional[float]:
        """
        Return where the step just read began: the first sample of the rise that made it.

        Never later than where the current first rose half a step above its level.
        """
        start = _rise_start(self._currents, self._stop_current[scheme] / 16)
        if self._rise_since is None:
            return start
        return min(start, self._rise_since) if start is not None else self._rise_since

    def _gaps(self, angle: float, scheme: str) -> tuple[float, float, float]:
        """Return the predicted gap at ``angle`` (nominal, least, most), m."""
        travel = self._contact_x - float(self.geometry.carrier(angle)[0])
        least, nominal, most = self.config.travel_ratios[scheme]
        start = self.initial_gap
        if not math.isfinite(start):
            return math.inf, math.inf, math.inf
        return start - nominal * travel, start - most * travel, start - least * travel

    def _plausible(self, least: float, most: float) -> bool:
        """
        Whether the part can be on the stop now, by the gap predicted from its first contact.

        The part of the goal's size touched the plate at a gap the guide holds, and the range of
        gaps the travel ratios allow includes 0 (within ``gap_tolerance``): the fastest ratio
        has brought it to S, and the slowest would not have carried it past S yet.
        """
        tolerance = self.config.gap_tolerance
        if self.initial_gap is None or not (-tolerance <= self.initial_gap
                                            <= self.geometry.max_offset):
            return False
        return least <= tolerance and most >= -tolerance

    def _angle_residual(self, predicted: float, angle: float, scheme: str) -> float:
        """Return measured minus predicted stop angle (rad), from the predicted gap left."""
        step = 1e-3
        rate = (float(self.geometry.carrier(angle)[0])
                - float(self.geometry.carrier(angle + step)[0])) / step
        nominal = self.config.travel_ratios[scheme][1]
        return -predicted / (nominal * rate) if rate > 0 else math.nan

    def _observation(self, gap: float, on_stop: bool, angle: float) -> Observation:
        """Analyse the placed supports (cached: the analysis changes only with what is placed)."""
        touching = self.contact_angle is not None
        key = (touching, on_stop)
        cached = self._cache.get(key)
        if cached is None:
            length = float(self.part.length)
            # The rank does not depend on where along the guide the part is: the supports are
            # placed at a gap of 10 mm (on the stop: 0) once for each set of supports.
            placed_gap = 0.0 if on_stop else 0.01
            clamp = self._clamp(angle, placed_gap) if touching else None
            # On S, a part that can turn about its contact there keeps only what the motor
            # confirms: the guide's end under S, not its face's far end.
            confirmed = not (on_stop and self.pivot_height > PIVOT_HEIGHT)
            contacts = placed_supports(self._outline, length, placed_gap, on_stop, clamp,
                                       face_confirmed=confirmed)
            # The motor cannot tell the clamping force: the model never says clamped.
            cached = replace(self.observer.observe(0.0, contacts, 0.0, symmetry=self._symmetry),
                             clamped=False)
            self._cache[key] = cached
        return replace(cached, distance_to_stop=gap)

    def _clamp(self, angle: float,
               gap: float) -> 'tuple[NDArray[np.float64], NDArray[np.float64]]':
        """Return the push of the contact link: on the top corner of the part, along the plate."""
        (x1, z1), (x2, z2) = self.geometry.pad_segment(angle)
        along = np.array([x2 - x1, z2 - z1]) / math.hypot(x2 - x1, z2 - z1)
        normal = np.array([along[1], -along[0]])
        if normal[1] > 0:
            normal = -normal
        top = self._outline[np.argmax(self._outline[:, 1] + 1e-3 * self._outline[:, 0])]
        return np.array([top[0] + gap, top[1]]), normal

    def part_lost(self, state: Any) -> bool:
        """Whether a held part is gone: the jaws closed on to the motor's end stop."""
        return state.motor.position >= self.geometry.motor_range[1] - self.config.end_margin
