"""
One grasp in the simulation without ROS: the backend, the contact locator and the grasp executor.

This is what ``adaptive-gripper simulate``, the tests, the benches and the sweeps run. The loop
is the ROS driver's, in-process: step the backend one control period, turn its contacts into a
locating state (:class:`~adaptive_gripper.locating.locator.ContactLocator`), tick the
:class:`~adaptive_gripper.grasp.GraspController`, until the controller ends the grasp (it always
does: its timeout bounds the run, and the loop stops one control period after it).
"""

from dataclasses import dataclass, field
import math
import time
from typing import Callable, Optional, Union

from adaptive_gripper.grasp import GraspConfig, GraspController, GraspStatus
from adaptive_gripper.hardware.interface import HardwareState
from adaptive_gripper.hardware.sim_backend import SimulatedGripper
from adaptive_gripper.locating.locator import ContactLocator, LocatingSnapshot
from adaptive_gripper.locating.stages import ADAPTING, LOCATED, stage_name
from adaptive_gripper.parts import PartSpec
import numpy as np
from numpy.typing import NDArray

#: Control period of the in-process loop, s (the ROS driver's default rate is 100 Hz too).
CONTROL_PERIOD = 0.01

#: Names of the frames handed to the ``on_frame`` callback (the paper's Fig. 10 rows).
FRAME_NAMES = ('first_contact', 'mid_location', 'on_stop')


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
    :param gaps: (time since the start, gap to the stop in m) at every control period
    :param adaptation_time: time spent in ADAPTING (Stage 1), s
    :param cpu_time: CPU time of this process while the grasp was simulated, s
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

    def as_dict(self) -> dict:
        """Return the contract's JSON keys of ``simulate`` plus the extras."""
        return {'success': self.success, 'location_time': self.location_time,
                'sim_time': self.sim_time, 'wall_time': self.wall_time,
                'stages': [[round(t, 6), name] for t, name in self.stages],
                'error': self.error, 'message': self.message, 'error_code': self.error_code,
                'adaptation_time': self.adaptation_time}


FrameCallback = Callable[[str, SimulatedGripper], None]
ProgressCallback = Callable[[float, HardwareState, LocatingSnapshot], None]


def run_grasp(gripper: SimulatedGripper, part: PartSpec, scheme: Union[str, int] = 'basic',
              offset: float = 0.03, yaw: float = 0.0, max_current: float = 0.0,
              timeout: float = 0.0, config: 'GraspConfig | None' = None,
              on_frame: 'FrameCallback | None' = None,
              on_progress: 'ProgressCallback | None' = None) -> GraspRun:
    """
    Spawn ``part`` and grasp it once; return the outcome.

    :param gripper: the simulated gripper (spawning the part resets it)
    :param part: the part
    :param scheme: 'basic' or 'joint_b_fixed' (the rigid design: basic only)
    :param offset: a, the part's initial gap to the stop S, m
    :param yaw: psi, the part's initial turn about Z, rad
    :param max_current: driver current limit, A (0: the grasp configuration's)
    :param timeout: time limit, s (0: the grasp configuration's)
    :param config: grasp configuration (None: :class:`GraspConfig` defaults)
    :param on_frame: called with a name of :data:`FRAME_NAMES` at first contact, at half the
        way to the stop and when located
    :param on_progress: called every control period with (wall time so far, state, locating)
    :raises ValueError: a bad part placement or goal (nothing is run then)
    """
    controller = GraspController(gripper, config)
    gripper.spawn_part(part, offset, yaw)
    locator = ContactLocator()
    start = gripper.read().stamp
    status = controller.start(scheme, max_current, timeout, start)
    locator.start(start)
    wall_start = time.perf_counter()
    cpu_start = time.process_time()
    frames: set[str] = set()
    gaps: list[tuple[float, float]] = []
    contact_gap = math.nan
    limit = controller.timeout + 10 * CONTROL_PERIOD
    while not status.done:
        state = gripper.step(CONTROL_PERIOD)
        gap = gripper.part_gap()
        snapshot = locator.update(state.stamp, state.contacts, gap,
                                  gripper.part_weight_wrench(), gripper.part_symmetry())
        status = controller.tick(state, snapshot)
        gaps.append((state.stamp - start, gap))
        if on_frame is not None:
            contact_gap = _frames(on_frame, gripper, snapshot, gap, contact_gap, frames)
        if on_progress is not None:
            on_progress(time.perf_counter() - wall_start, state, snapshot)
        if state.stamp - start > limit and not status.done:
            status = controller.cancel(state.stamp, 'the simulation loop overran the timeout')
    wall = time.perf_counter() - wall_start
    cpu = time.process_time() - cpu_start
    machine = locator.machine
    if not status.success:
        machine.fail(gripper.read().stamp, status.error)
    run = _outcome(status, machine.history, start, gripper.read().stamp - start, wall, gaps)
    run.cpu_time = cpu
    return run


def _frames(on_frame: FrameCallback, gripper: SimulatedGripper, snapshot: LocatingSnapshot,
            gap: float, contact_gap: float, frames: set[str]) -> float:
    """Hand the Fig. 10 frames to the callback once each; return the gap at first contact."""
    if snapshot.stage >= ADAPTING and 'first_contact' not in frames:
        frames.add('first_contact')
        on_frame('first_contact', gripper)
        contact_gap = gap
    if ('mid_location' not in frames and math.isfinite(contact_gap)
            and (gap <= contact_gap / 2 or snapshot.stage >= LOCATED)):
        frames.add('mid_location')
        on_frame('mid_location', gripper)
    if snapshot.stage >= LOCATED and 'on_stop' not in frames:
        frames.add('on_stop')
        on_frame('on_stop', gripper)
    return contact_gap


def _outcome(status: GraspStatus, history: list[tuple[float, int]], start: float,
             sim_time: float, wall: float, gaps: list[tuple[float, float]]) -> GraspRun:
    stages = [(t - start, stage_name(stage)) for t, stage in history]
    adaptation = 0.0
    for (onset, stage), following in zip(history, history[1:] + [(start + sim_time, 0)]):
        if stage == ADAPTING:
            adaptation += following[0] - onset
    return GraspRun(success=status.success, location_time=status.location_time,
                    sim_time=sim_time, wall_time=wall, stages=stages, error=status.error,
                    message=status.message, error_code=status.error_code, gaps=gaps,
                    adaptation_time=adaptation)


def gap_series(run: GraspRun) -> NDArray[np.float64]:
    """Return the run's (time, gap) samples as an array, shape (K, 2)."""
    return np.array(run.gaps).reshape(-1, 2)
