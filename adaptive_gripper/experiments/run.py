"""
One grasp in the simulation without ROS: the driver's own loop, ticked in a plain loop.

This is what ``adaptive-gripper simulate``, the tests, the benches and the sweeps run. It is the
ROS driver's path without ROS: the same :class:`~adaptive_gripper.control.loop.DriverLoop` at
the same control rate (``config/gripper_driver.yaml``) steps the backend, turns its contacts
into a locating state and ticks the grasp executor, until the executor ends the grasp (it always
does: its timeout bounds the run). The locator (``source``: the contacts, or the motor alone
for the model) sees the goal's part and what its source reads, nothing else; the true gap
recorded in :attr:`GraspRun.gaps` is for reports and pictures, never an input.
"""

from dataclasses import dataclass, field
import math
import time
from typing import Any, Callable, Optional, Union

from adaptive_gripper.control.grasp import ERROR_STOPPED, GraspConfig, scheme_code, SCHEMES
from adaptive_gripper.control.jobs import DriverSettings, GraspGoal, GraspOutcome
from adaptive_gripper.control.loop import DriverLoop
from adaptive_gripper.files import node_parameters
from adaptive_gripper.hardware.interface import check_sim_fault, HardwareState
from adaptive_gripper.locating import sources
from adaptive_gripper.locating.locator import ContactLocator, LocatingSnapshot
from adaptive_gripper.locating.stages import ADAPTING, is_located, stage_name
from adaptive_gripper.parts import PartSpec
from adaptive_gripper.signals import check_stop
from adaptive_gripper.sim.backend import SimulatedGripper

#: Names of the frames handed to the ``on_frame`` callback (the paper's Fig. 10 rows).
FRAME_NAMES = ('first_contact', 'mid_location', 'on_stop')


def driver_settings() -> DriverSettings:
    """Return the driver's settings of ``config/gripper_driver.yaml`` (the ROS node's defaults)."""
    values = node_parameters('gripper_driver')
    for group in ('sim', 'rigid'):
        for name, value in (values.pop(group, None) or {}).items():
            values[f'{group}.{name}'] = value
    return DriverSettings.from_values(values)


@dataclass
class GraspRun:
    """
    The outcome of one simulated grasp.

    :param success: located (and held) before the timeout
    :param location_time: first contact of the contact link until located, s (None on failure)
    :param sim_time: simulated time of the grasp, from the start of closing, s
    :param wall_time: wall-clock time the grasp took to simulate, s
    :param stages: (onset time since the start, stage name), in order
    :param error: '' on success, else the failure's name ('no_contact', 'stalled', ...)
    :param message: what happened, in words
    :param error_code: the contract's error code
    :param gaps: (time since the start, true gap to the stop in m) at every control period
    :param adaptation_time: time spent in ADAPTING (Stage 1), s
    :param cpu_time: CPU time of this process while the grasp was simulated, s
    :param samples: (time since the start, stage) of every control sample, as published on
        ``locating_state`` during a grasp
    :param source: the locating source the grasp decided on
    :param compare: with ``compare``: the other source's stages, location time, the share of
        samples on which both agree and each one's cost per sample (s)
    :param final_state: the locating state the grasp answered with (:func:`state_summary`)
    :param truth: what only the simulator knows at the answer, for validation (never read by a
        source or the executor): ``on_stop`` (the engine has the part touching S) and
        ``distance_to_stop`` (the gap between the part's collision shape and S, m)
    :param relocations: how many times the drive closed again after the part left S
    """

    success: bool
    location_time: Optional[float]
    sim_time: float
    wall_time: float
    stages: list[tuple[float, str]]
    error: str
    message: str
    error_code: int
    gaps: list[tuple[float, float]] = field(default_factory=list)
    adaptation_time: float = 0.0
    cpu_time: float = 0.0
    samples: list[tuple[float, int]] = field(default_factory=list)
    source: str = 'contacts'
    compare: Optional[dict] = None
    final_state: dict = field(default_factory=dict)
    truth: dict = field(default_factory=dict)
    relocations: int = 0

    def as_dict(self) -> dict:
        """Return the contract's JSON keys of ``simulate`` plus the extras."""
        return {'success': self.success, 'location_time': self.location_time,
                'sim_time': self.sim_time, 'wall_time': self.wall_time,
                'stages': [[round(t, 6), name] for t, name in self.stages],
                'error': self.error, 'message': self.message, 'error_code': self.error_code,
                'adaptation_time': self.adaptation_time, 'estimator': self.source,
                'final_state': self.final_state, 'truth': self.truth,
                'relocations': self.relocations,
                **({'compare': self.compare} if self.compare is not None else {})}


def state_summary(snapshot: LocatingSnapshot) -> dict:
    """Return a locating state as the JSON of ``simulate``'s ``final_state`` (SI; nan: null)."""
    distance = float(snapshot.distance_to_stop)
    return {'stage': snapshot.stage_name, 'rank': int(snapshot.rank), 'dof': int(snapshot.dof),
            'distance_to_stop': distance if math.isfinite(distance) else None,
            'reactions_positive': bool(snapshot.reactions_positive),
            'contact_count': int(snapshot.contact_count), 'source': snapshot.source}


FrameCallback = Callable[[str, SimulatedGripper, LocatingSnapshot], None]
ProgressCallback = Callable[[float, HardwareState, LocatingSnapshot], None]


def run_grasp(gripper: SimulatedGripper, part: PartSpec, scheme: Union[str, int] = 'basic',
              offset: float = 0.03, yaw: float = 0.0, max_current: float = 0.0,
              timeout: float = 0.0, config: 'GraspConfig | None' = None,
              on_frame: 'FrameCallback | None' = None,
              on_progress: 'ProgressCallback | None' = None,
              settings: 'DriverSettings | None' = None, source: str = 'contacts',
              compare: bool = False, locator_factory: 'Callable[[], Any] | None' = None,
              goal_part: 'PartSpec | None' = None, fault: str = '',
              fault_after: float = 0.0) -> GraspRun:
    """
    Spawn ``part`` and grasp it once, through the driver's loop; return the outcome.

    :param gripper: the simulated gripper (spawning the part resets it)
    :param part: the part
    :param scheme: 'basic' or 'joint_b_fixed' (the rigid design: basic only)
    :param offset: a, the part's initial gap to the stop S, m
    :param yaw: psi, the part's initial turn about Z, rad
    :param max_current: driver current limit, A (0: the driver's default current)
    :param timeout: time limit, s (0: the driver's default timeout)
    :param config: grasp configuration (None: the driver's, from ``settings``)
    :param on_frame: called with a name of :data:`FRAME_NAMES`, the gripper and the locating
        state at first contact, at half the way to the stop and when located
    :param on_progress: called every control period with (wall time so far, state, locating)
    :param settings: the driver's settings (None: ``config/gripper_driver.yaml``)
    :param source: the locating source the grasp decides on: 'contacts', 'model' or 'auto'
        (contacts when the backend senses them, else the model)
    :param compare: run the other source beside it (its stages in :attr:`GraspRun.compare`)
    :param locator_factory: makes the grasp's locator instead (None: from ``source`` and
        ``compare``)
    :param goal_part: the part the goal names when it is not the one spawned (validation of a
        wrong goal: the gripper holds ``part``, the goal says ``goal_part``); None: ``part``
    :param fault: a simulated fault to inject (a kind of ``sim/inject_fault``: 'part_jam',
        'motor_stall', ...; '': none) ...
    :param fault_after: ... that long into the grasp, s of the loop's time (0: as the grasp
        starts, before its first control period), with the service's ``after`` semantics
    :raises ValueError: a bad part placement, goal or fault (nothing is run then)
    """
    settings = settings or driver_settings()
    code = scheme_code(scheme)
    names = {value: name for name, value in SCHEMES.items()}
    made: list = []
    if locator_factory is None:
        source = sources.resolve_source(source, gripper.state.contacts is not None)
    build = locator_factory or sources.factory(
        source, compare, current_resolution=gripper.capabilities.current_resolution)

    def tracked() -> Any:
        made.append(build())
        return made[-1]
    loop = DriverLoop(gripper, settings, locator_factory=tracked, grasp_config=config)
    grasp_config = config or settings.grasp_config(gripper.capabilities.supply_voltage)
    if fault:
        check_sim_fault(fault, 0.0)
        if not (math.isfinite(fault_after) and 0.0 <= fault_after <= 3600.0):
            raise ValueError(f'the fault must come within [0, 3600] s, got {fault_after}')
    loop.spawn(part, offset, yaw)
    # The request runs at the first tick, before the grasp starts in it (after 0: the fault
    # is in effect from the grasp's first control period on).
    armed = loop.inject_fault(fault, after=fault_after) if fault else None
    if goal_part is not None:
        # The goal names another part than the one lying there: start on it all the same.
        loop.spawned = (goal_part, float(offset), float(yaw))
    goal = GraspGoal(part=goal_part or part, scheme=names[code],
                     max_current=float(max_current) or grasp_config.current_limit,
                     timeout=float(timeout) or grasp_config.timeout)
    future = loop.submit_grasp(goal)
    wall_start = time.perf_counter()
    cpu_start = time.process_time()
    frames: set[str] = set()
    gaps: list[tuple[float, float]] = []
    samples: list[tuple[float, int]] = []
    contact_gap = math.nan
    start = gripper.state.stamp
    # The executor ends every grasp by its timeout; this bounds the loop should it not.
    ticks_left = int(goal.timeout * settings.control_rate) + 100
    while not future.done() and ticks_left > 0:
        check_stop()
        ticks_left -= 1
        output = loop.tick()
        if not output.grasp_sample:
            continue
        state, snapshot = output.state, output.locating
        gap = gripper.probe.gap()
        gaps.append((state.stamp - start, gap))
        samples.append((state.stamp - start, snapshot.stage))
        if on_frame is not None:
            contact_gap = _frames(on_frame, gripper, snapshot, gap, contact_gap, frames)
        if on_progress is not None:
            on_progress(time.perf_counter() - wall_start, state, snapshot)
    if not future.done():
        loop.stop_active(ERROR_STOPPED, 'the simulation loop overran the timeout')
        loop.tick()
    if armed is not None:
        armed.result(0)
    # The truth at the answer's tick, for validation only: nothing reads it back.
    touching, true_gap = gripper.probe.stop_truth()
    wall = time.perf_counter() - wall_start
    cpu = time.process_time() - cpu_start
    outcome = future.result()
    if not outcome.success and not math.isfinite(outcome.start_stamp):
        raise ValueError(outcome.message)
    run = _outcome(outcome, start, wall, gaps)
    run.final_state = state_summary(outcome.final)
    run.truth = {'on_stop': touching, 'distance_to_stop': true_gap}
    run.relocations = loop.controller.status.relocations
    run.cpu_time = cpu
    run.samples = samples
    run.source = source
    locator = made[-1] if made else None
    if isinstance(locator, sources.CompareLocator):
        run.compare = _comparison(locator, start)
    return run


def _comparison(locator: 'sources.CompareLocator', start: float) -> dict:
    """Return the shadow source's view of a grasp beside the selected one's."""
    shadow = locator.shadow
    ticks = len(locator.samples)
    history = [(round(t - start, 6), stage_name(stage)) for t, stage in shadow.machine.history]
    return {'source': 'model' if isinstance(locator.primary, ContactLocator) else 'contacts',
            'error': locator.shadow_error, 'stages': history,
            'location_time': shadow.machine.location_time,
            'selected_location_time': locator.primary.machine.location_time,
            'stage_agreement': sources.stage_agreement(locator.samples),
            'ticks': ticks,
            'cost_per_tick': {'selected': locator.cost['primary'] / max(1, ticks),
                              'other': locator.cost['shadow'] / max(1, ticks)},
            'model_residual': getattr(locator.primary if not isinstance(
                locator.primary, ContactLocator) else shadow, 'residual', math.nan)}


def _frames(on_frame: FrameCallback, gripper: SimulatedGripper, snapshot: LocatingSnapshot,
            gap: float, contact_gap: float, frames: set[str]) -> float:
    """Hand the Fig. 10 frames to the callback once each; return the gap at first contact."""
    if snapshot.stage >= ADAPTING and 'first_contact' not in frames:
        frames.add('first_contact')
        on_frame('first_contact', gripper, snapshot)
        contact_gap = gap
    if ('mid_location' not in frames and math.isfinite(contact_gap)
            and (gap <= contact_gap / 2 or is_located(snapshot.stage))):
        frames.add('mid_location')
        on_frame('mid_location', gripper, snapshot)
    if is_located(snapshot.stage) and 'on_stop' not in frames:
        frames.add('on_stop')
        on_frame('on_stop', gripper, snapshot)
    return contact_gap


def _outcome(outcome: GraspOutcome, start: float, wall: float,
             gaps: list[tuple[float, float]]) -> GraspRun:
    history = list(outcome.history)
    sim_time = outcome.total_time
    stages = [(t - start, stage_name(stage)) for t, stage in history]
    adaptation = 0.0
    for (onset, stage), following in zip(history, history[1:] + [(start + sim_time, 0)]):
        if stage == ADAPTING:
            adaptation += following[0] - onset
    return GraspRun(success=outcome.success,
                    location_time=outcome.location_time if outcome.success else None,
                    sim_time=sim_time, wall_time=wall, stages=stages, error=outcome.error,
                    message=outcome.message, error_code=outcome.error_code, gaps=gaps,
                    adaptation_time=adaptation)
