"""
The driver loop: one control tick at a time, every grasp through the same steps (pure).

The ROS driver node runs :meth:`DriverLoop.tick` in its control thread; ``adaptive-gripper
simulate`` (:func:`adaptive_gripper.experiments.run.run_grasp`) runs it in a plain loop. Both hand
a goal to :meth:`DriverLoop.submit_grasp` and get a :class:`concurrent.futures.Future` of its
:class:`GraspOutcome`; the loop starts the grasp at its next tick and, every tick, steps the
backend one control period, turns the sensed contacts into the locating state
(:class:`~adaptive_gripper.locating.locator.ContactLocator`) and lets the
:class:`~adaptive_gripper.control.grasp.GraspController` decide on that state.

Time: the loop owns the clock (:mod:`adaptive_gripper.control.clock`). Each tick takes its time
and period from it and hands both to the backend (``hardware.read(time, period)``, as
ros2_control hands them to its hardware); stamps, timeouts, the tick watchdog and every decision
use that time. On a simulation (the simulated clock) a grasp therefore makes the same decisions
tick for tick whoever asked for it and however fast the ticks run; on a real drive (the steady
clock) the time is the wall time its plant moves in.

Modes: ``grasping`` (a grasp runs), ``holding`` (a grasp succeeded: the drive holds the motor
where the part was located, and the grasp's source goes on observing, so the locating state is
live until ``release``), ``opening`` (``release``),
``settling`` (the motor was cut: the mechanism comes to rest) and ``idle`` (nothing is commanded
and nothing moves). In ``idle`` the loop reads the backend without stepping it: a simulated
gripper then holds still, so a part spawned and grasped later starts from the same state
however long it waited.

The loop is composed of objects with their own state: the
:class:`~adaptive_gripper.control.modes.ModeMachine` (the mode, and the judges of holding,
opening and settling), the :class:`~adaptive_gripper.control.requests.RequestQueue` (what other
threads ask), the grasp executor, the grasp's locator, the stall detector and the clock. It
carries out what they decide.

Requests from other threads (:meth:`submit`, :meth:`submit_grasp`, :meth:`stop_active`,
:meth:`stop`, :meth:`reset`, :meth:`release`, :meth:`inject_fault`) are queued and carried out
at the start of the next tick, in order. No exception leaves
:meth:`tick`: a failure inside it ends the active grasp with ERROR_HARDWARE, cuts the motor and
latches a fault until :meth:`reset`. So does a fault the backend reports in its state (the
grasp ends with the fault's own code) and a control tick that came late: a grasp tick more than
``tick_watchdog`` after the previous one on the loop's clock (the motor ran unsupervised).

The loop knows no concrete backend: a simulation is recognised by its
:class:`~adaptive_gripper.hardware.interface.SimulationControls` (spawn, reset, inject_fault).
"""

from concurrent.futures import Future
from dataclasses import replace
import math
import threading
import time
from typing import Any, Callable

from adaptive_gripper.control.clock import LoopClock, make_clock, STUCK_TICK
from adaptive_gripper.control.grasp import (ERROR_BUSY, ERROR_CANCELED, ERROR_HARDWARE,
                                            ERROR_INVALID_GOAL, ERROR_NONE, ERROR_STOPPED,
                                            GraspConfig, GraspController)
from adaptive_gripper.control.jobs import (DriverSettings, FeedbackCallback, GraspGoal, GraspJob,
                                           GraspOutcome, idle_snapshot, TickOutput)
from adaptive_gripper.control.modes import ModeMachine
from adaptive_gripper.control.requests import RequestQueue
from adaptive_gripper.control.stall import StallDetector
from adaptive_gripper.hardware.interface import (check_sim_fault, GripperHardware, HardwareError,
                                                 HardwareState, SimulationControls)
from adaptive_gripper.locating.locator import ContactLocator, LocatingSnapshot
from adaptive_gripper.locating.stages import (APPROACH, FAILED, IDLE, is_located, RELEASING,
                                              stage_name)
from adaptive_gripper.parts import PartSpec, same_part


class DriverLoop:
    """Runs the gripper one control tick at a time; see the module docstring."""

    def __init__(self, hardware: GripperHardware, settings: 'DriverSettings | None' = None,
                 locator_factory: 'Callable[[], Any] | None' = None,
                 grasp_config: 'GraspConfig | None' = None,
                 clock: 'LoopClock | None' = None) -> None:
        """
        Drive ``hardware``.

        :param settings: the driver's settings (None: the defaults)
        :param locator_factory: makes the locator of each grasp: a
            :class:`~adaptive_gripper.locating.locator.ContactLocator` or a
            :class:`~adaptive_gripper.locating.model.ModelLocator` (None: contacts, default
            tuning); its ``start(stamp, part)`` may refuse a goal with ValueError; its
            ``source`` names it in the states between grasps (without one: 'contacts')
        :param grasp_config: the grasp executor's configuration (None: from ``settings``)
        :param clock: the loop's clock (None: the simulated clock for a backend whose plant
            moves only as the loop steps it, else the steady clock)
        """
        self.hardware = hardware
        self.clock = clock or make_clock('auto', not hardware.capabilities.real_time)
        self.settings = settings or DriverSettings()
        self.locator_factory = locator_factory or ContactLocator
        self.grasp_config = grasp_config
        self.controller = GraspController(hardware, self._grasp_config())
        self.locator = self.locator_factory()
        self.modes = ModeMachine()
        self.requests = RequestQueue()
        self.fault = ''
        self.spawned: 'tuple[PartSpec, float, float] | None' = None
        #: The spawned part was grasped and then released (the opening moved it).
        self.part_released = False
        self._grasped_since_spawn = False
        self.counts = {'grasps': 0, 'succeeded': 0, 'failed': 0, 'refused': 0, 'ticks': 0}
        self._counts_lock = threading.Lock()
        self.last_error = ''
        #: Wall time from the start to the end of the last grasp, s (how fast the loop ran it).
        self.last_grasp_wall = 0.0
        self._grasp_wall_start = 0.0
        self._state = hardware.read(self.clock.now(), 0.0)
        self._locating = idle_snapshot(self._state.stamp, source=self._source())
        self._stall = StallDetector(self.settings.stall_window, self.controller.config.stall_speed)
        self._ticks_in_grasp = 0
        self._last_grasp_stamp: 'float | None' = None
        self._armed: 'tuple[str, float, float] | None' = None
        self._finished: 'list | None' = None

    # -- what it shows (any thread) ------------------------------------------------------------

    @property
    def mode(self) -> str:
        """Return the mode: idle, grasping, holding, opening or settling."""
        return self.modes.mode

    @property
    def hold_warning(self) -> str:
        """While holding: why the held part is not located now ('' while it is)."""
        return self.modes.hold_warning

    @property
    def busy(self) -> bool:
        """Whether a grasp is running or waiting to start."""
        return self.requests.busy

    @property
    def locating(self) -> LocatingSnapshot:
        """Return the latest locating state."""
        return self._locating

    @property
    def state(self) -> HardwareState:
        """Return the latest hardware state."""
        return self._state

    def in_gripper(self, part: PartSpec) -> bool:
        """Return whether ``part`` is the part last spawned (simulation)."""
        spawned = self.spawned
        return spawned is not None and same_part(spawned[0], part)

    # -- requests (any thread; carried out at the next tick) -----------------------------------

    def submit(self, command: Callable[[], Any]) -> Future:
        """
        Run ``command`` at the start of the next tick, in the loop's thread.

        :return: a future of its return value (or of the exception it raised)
        """
        return self.requests.submit(command)

    def submit_grasp(self, goal: GraspGoal,
                     feedback: 'FeedbackCallback | None' = None) -> Future:
        """
        Hand a validated goal to the loop; return a future of its :class:`GraspOutcome`.

        While a grasp runs, the goal policy decides: 'reject' ends the new goal at once with
        ERROR_BUSY, 'preempt' cancels the running grasp at the next tick and starts this one.
        A latched fault ends it at once with ERROR_HARDWARE.
        """
        job = GraspJob(goal=goal, future=Future(), feedback=feedback)
        fault = self.fault
        if fault:
            self.refuse(job.future, ERROR_HARDWARE, f'the driver has a latched fault ({fault}): '
                        'call reset, then send the goal again')
            return job.future
        preempt = ((ERROR_CANCELED, 'preempted by a newer goal')
                   if self.settings.goal_policy == 'preempt' else None)
        waits, displaced = self.requests.offer(job, preempt)
        if not waits:
            self.refuse(job.future, ERROR_BUSY, 'a grasp is already running: wait for it to '
                        'end, cancel it, or call stop (goal_policy is reject)')
        elif displaced is not None:
            self._answer(displaced, self._never_started(displaced))
        return job.future

    def refuse(self, future: Future, code: int, message: str) -> None:
        """End a goal that cannot run with ``code`` and ``message`` (nothing moves)."""
        self._count('refused')
        future.set_result(GraspOutcome(success=False, error_code=code, message=message,
                                       location_time=0.0, total_time=0.0,
                                       final=self._locating, error='refused'))

    def stop_active(self, code: int, message: str) -> bool:
        """Ask the loop to end the running (or waiting) grasp; return whether there was one."""
        return self.requests.stop(code, message)

    def stop(self, message: str = 'stopped by the stop service') -> Future:
        """
        Cut the motor and end the active grasp (ERROR_STOPPED); a future of the answer.

        :param message: the ended grasp's result message
        """
        active = self.stop_active(ERROR_STOPPED, message)

        def command() -> str:
            self._cut_motor()
            return 'motor at 0 V' + (', grasp aborted' if active else '')
        return self.submit(command)

    def fail(self, message: str) -> Future:
        """
        Latch a fault found outside the tick (a failure of the thread that ticks the loop).

        The active grasp ends with ERROR_HARDWARE and ``message``, the motor is cut, and new
        goals are refused until :meth:`reset`, as after a fault inside the tick.

        :return: a future of the answer in words
        """
        self.stop_active(ERROR_HARDWARE, message)

        def command() -> str:
            if not self.fault:
                self.fault = message
                self.last_error = f'internal error: {message}'
            self._cut_motor()
            return f'fault latched: {message}'
        return self.submit(command)

    def reset(self) -> Future:
        """End the active grasp, cut the motor, clear latched faults; a future of the answer."""
        self.stop_active(ERROR_STOPPED, 'ended by the reset service')

        def command() -> str:
            # First reconnect a lost link (clear_faults), then the motor can be commanded.
            self.hardware.clear_faults()
            self._cut_motor()
            self._armed = None
            if self.fault and isinstance(self.hardware, SimulationControls):
                # After a fault the scene is suspect: the next goal spawns a fresh one.
                self.spawned = None
            self.fault = ''
            return 'faults cleared, motor at 0 V'
        return self.submit(command)

    def inject_fault(self, kind: str, duration: float = 0.0, after: float = 0.0) -> Future:
        """
        Inject a simulated fault at the next tick (simulation only); a future of the answer.

        :param after: > 0: arm it instead, to be injected once the active (or next) grasp has
            run this long, s of the loop's time (``reset`` disarms it)
        :return: a future of ``(what, stamp)``: the injection in words and the loop's time at
            which it took effect (or was armed), s; or of the ValueError of a bad request
        """
        def command() -> tuple[str, float]:
            if not isinstance(self.hardware, SimulationControls):
                raise ValueError('this backend cannot inject faults: it is not a simulation')
            if not (math.isfinite(after) and 0.0 <= after <= 3600.0):
                raise ValueError(f'after must be within [0, 3600] s, got {after}')
            check_sim_fault(kind, duration)
            if kind == 'stuck_tick' and not self.clock.simulated:
                raise ValueError('a stuck tick needs the simulated clock (on the steady clock '
                                 'the watchdog sees real late ticks)')
            if after > 0.0:
                self._armed = (kind, float(duration), float(after))
                return f'{kind} armed: injected {after:g} s into the grasp', self._state.stamp
            return self._inject(kind, duration), self._state.stamp
        return self.submit(command)

    def release(self) -> Future:
        """
        End the active grasp and open the jaws.

        A release while the jaws are opening joins that opening (a client that sends its
        request again gets the same answer as the first).

        :return: a future of the outcome in words, set when the opening has ended: 'jaws open',
            or why not; it raises RuntimeError when the jaws could not start opening
        """
        self.stop_active(ERROR_STOPPED, 'ended by the release service')
        done: Future = Future()

        def command() -> None:
            self._finish_stopped()
            # The opening moves the part it lets go of: a simulated part grasped since it was
            # placed no longer lies where it was placed (see DriverLoop._regrasp_refusal).
            self.part_released = self.part_released or self._grasped_since_spawn
            opening = self.modes.opening
            if opening is not None and self.mode == 'opening':
                opening.add_done_callback(lambda ended: _follow(ended, done))
                return
            # Open with the driver's full current: a grasp's own limit may not break a clamp.
            self.hardware.set_current_limit(self.settings.max_current)
            self.hardware.open_jaws()
            self.modes.begin_opening(done)
            self._set_mode('opening')
            self._locating = replace(self._locating, stage=RELEASING,
                                     stage_name=stage_name(RELEASING))
        started = self.submit(command)
        started.add_done_callback(
            lambda future: future.exception() is not None and not done.done()
            and done.set_exception(RuntimeError(f'cannot open: {future.exception()}')))
        return done

    def _source(self) -> str:
        """Return the name of the locator's source, as the states between grasps give it."""
        return getattr(self.locator, 'source', 'contacts')

    def spawn(self, part: PartSpec, offset: float, yaw: float = 0.0) -> None:
        """
        Spawn ``part`` in a fresh mechanism (open, joint B free): simulation, loop thread only.

        :raises ValueError: the backend cannot spawn parts, or a placement it refuses
        """
        hardware = self.hardware
        if not isinstance(hardware, SimulationControls):
            raise ValueError('this backend cannot spawn parts: it is not a simulation')
        hardware.reset()
        hardware.spawn_part(part, offset, yaw)
        self.spawned = (part, float(offset), float(yaw))
        self.part_released = self._grasped_since_spawn = False
        self.modes.end_opening('the opening was interrupted by a spawn')
        self._state = self.hardware.read(self.clock.now(), 0.0)
        self._locating = idle_snapshot(self._state.stamp, source=self._source())
        # A fresh scene is at rest: nothing steps it until the next command.
        self._set_mode('idle')

    # -- the tick (the loop's thread) ----------------------------------------------------------

    def tick(self, publish: 'Callable[[TickOutput], None] | None' = None) -> TickOutput:
        """
        Run one control tick: requests, then one control period of the active mode.

        :param publish: called with the tick's output before any goal it ended is answered (so
            that a client sees the last locating state before the result)
        :return: the tick's output
        """
        finished: list[tuple[Future, GraspOutcome]] = []
        self._finished = finished
        try:
            output = self._tick()
        except Exception as error:  # noqa: B902 (a fault of any kind must not stop the loop)
            output = self._fault(f'{type(error).__name__}: {error}', finished)
        finally:
            self._finished = None
        try:
            if publish is not None:
                publish(output)
        finally:
            # Every goal the tick ended is answered, whatever became of its publishing.
            for future, outcome in finished:
                future.set_result(outcome)
        return output

    def _tick(self) -> TickOutput:
        self.requests.run_commands()
        self._take_job()
        self._fire_armed()
        previous = self._locating.stage
        stepped = self.mode != 'idle'
        # Idle: no time passes on a simulated clock (the plant holds still); a steady clock
        # counts what really elapsed.
        now, period = self.clock.tick(self.settings.period if stepped else 0.0)
        state = self.hardware.read(now, period)
        state = self._watch(state)
        self._state = state
        self.counts['ticks'] += 1
        stalled = self._stall.update(state.stamp, state.motor) if stepped else self._stall.stalled
        grasp_sample = False
        job = self.requests.running
        mode = self.mode
        if mode == 'grasping' and job is not None:
            grasp_sample = True
            self._grasp_tick(job, state)
        elif mode == 'holding':
            self._hold_tick(state)
        elif mode == 'opening':
            self._open_tick(state)
        elif mode == 'settling' and self.modes.settled(state):
            self._set_mode('idle')
        if not grasp_sample and self._locating.stamp != state.stamp:
            self._locating = replace(self._locating, stamp=state.stamp)
        return TickOutput(state=state, locating=self._locating, stalled=stalled,
                          stepped=stepped, grasp_sample=grasp_sample,
                          stage_changed=self._locating.stage != previous)

    def _watch(self, state: HardwareState) -> HardwareState:
        """Latch the backend's faults; add a late grasp tick to them (the tick watchdog)."""
        last, self._last_grasp_stamp = self._last_grasp_stamp, None
        if self.mode == 'grasping':
            self._last_grasp_stamp = state.stamp
            gap = state.stamp - last if last is not None else 0.0
            if gap > self.settings.tick_watchdog:
                text = (f'control tick stuck: {gap:.3f} s since the last tick '
                        f'(watchdog {self.settings.tick_watchdog:g} s)')
                # Kinds line up with the faults (a backend that names none: 'drive').
                kinds = state.fault_kinds + ('drive',) * (len(state.faults)
                                                          - len(state.fault_kinds))
                state = replace(state, faults=state.faults + (text,),
                                fault_kinds=kinds + ('stuck_tick',))
        if state.faults and not self.fault:
            self.fault = '; '.join(state.faults)
            self.last_error = f'hardware fault: {self.fault}'
            if self.mode == 'holding':
                # The hold ends here: the state says so at once, not the located of before.
                self._fail_locating(state.stamp, self.last_error)
            if self.mode in ('holding', 'opening'):
                self._cut_motor()
        return state

    def _take_job(self) -> None:
        """End a grasp asked to stop; start a waiting one once none runs."""
        job = self.requests.running
        if job is not None and job.stop is not None:
            self._end_grasp(job, *job.stop)
        waiting = self.requests.take_waiting()
        if waiting is None:
            return
        if waiting.stop is not None:
            self._answer(waiting, self._never_started(waiting))
            return
        self._start_grasp(waiting)

    def _regrasp_refusal(self, goal: GraspGoal) -> 'tuple[int, str] | None':
        """
        Return why a goal cannot grasp the part that is in the gripper now (code, message).

        A part held after a grasp: a grasp from the hold would only stall, so the goal waits for
        ``release``. In simulation, a part grasped and released since it was placed lies where
        the opening left it (up to 140 mm from the stop S, ``bench/regrasp.py``; a grasp there
        is located about half the time): the goal is refused until the part is placed again.
        On a real drive the driver cannot know where a released part lies and grasps again.
        """
        simulated = isinstance(self.hardware, SimulationControls)
        same = not simulated or self.in_gripper(goal.part)
        if self.mode == 'holding' and same:
            return ERROR_BUSY, ('the gripper holds the part of the last grasp: call release '
                                'first (a grasp from the hold would only stall)')
        if simulated and same and self.part_released:
            name = goal.part.preset or goal.part.shape
            return ERROR_INVALID_GOAL, (
                f'the part {name} was grasped and released since it was placed, and the '
                'opening moves a released part (often out of reach): place it again '
                '(sim/spawn_part, or grasp --offset A), or grasp another part')
        return None

    def _start_grasp(self, job: GraspJob) -> None:
        goal = job.goal
        settings = self.settings
        refusal = self._regrasp_refusal(goal)
        if refusal is not None:
            self._count('refused')
            self._answer(job, GraspOutcome(
                success=False, error_code=refusal[0], message=refusal[1], location_time=0.0,
                total_time=0.0, final=self._locating, error='refused'))
            return
        try:
            if (isinstance(self.hardware, SimulationControls)
                    and not self.in_gripper(goal.part)):
                self.spawn(goal.part, settings.default_offset, settings.default_yaw)
            self.modes.end_opening('the opening was interrupted by a grasp')
            self.controller.config = self._grasp_config()
            stamp = self._state.stamp
            # The locator first: a source that cannot follow this goal (a model source given a
            # part its geometry cannot hold) refuses it before the motor moves.
            locator = self.locator_factory()
            locator.start(stamp, goal.part)
            job.status = self.controller.start(goal.scheme, goal.max_current, goal.timeout,
                                               stamp=stamp)
        except ValueError as error:
            self._answer(job, GraspOutcome(
                success=False, error_code=ERROR_INVALID_GOAL,
                message=f'the grasp could not start: {error}', location_time=0.0,
                total_time=0.0, final=self._locating, error='invalid'))
            return
        except HardwareError:
            # The drive failed as the grasp started (a lost line): the tick's fault latch
            # answers the goal with it.
            self.requests.start(job)
            raise
        job.start_stamp = stamp
        self._grasped_since_spawn = True
        self._grasp_wall_start = time.perf_counter()
        self.locator = locator
        self._locating = idle_snapshot(stamp, APPROACH, self._source())
        self._ticks_in_grasp = 0
        # The watchdog measures from this grasp's first tick, not from the last grasp's (a spawn
        # in between settles the part for a while of backend time).
        self._last_grasp_stamp = None
        self.requests.start(job)
        self._set_mode('grasping')

    def _grasp_tick(self, job: GraspJob, state: HardwareState) -> None:
        snapshot = self.locator.step(state)
        self._locating = snapshot
        job.status = self.controller.tick(state, snapshot)
        self._ticks_in_grasp += 1
        every = max(1, round(self.settings.control_rate / self.settings.feedback_rate))
        if job.feedback is not None and self._ticks_in_grasp % every == 0:
            job.feedback(snapshot, state, job.status.elapsed)
        status = job.status
        if not status.done:
            return
        if status.success:
            self._set_mode('holding')
            self._complete(job, ERROR_NONE, status.message)
        else:
            self._end_grasp(job, status.error_code, status.message, status.error)

    def _hold_tick(self, state: HardwareState) -> None:
        """
        Hold the part: the drive keeps its hold and the source keeps observing (a live state).

        The grasp's source judges every sample as during the grasp, so a part that slips off S
        or loses rank leaves LOCATED within the stage machine's ``drop_time``
        (:attr:`hold_warning` then says so); a part gone altogether (no contact, or for the
        model the jaws closed on to their end stop) for ``lost_time`` ends the hold: FAILED,
        motor cut.
        """
        hold = self.controller.hold
        if hold is not None:
            self.hardware.set_voltage(hold.voltage(state.motor.position))
        snapshot = self.locator.step(state)
        self._locating = snapshot
        lost = self.modes.judge_hold(state.stamp, is_located(snapshot.stage), snapshot,
                                     self.locator.part_lost(state),
                                     self.controller.config.lost_time)
        if lost:
            self._cut_motor()
            self.last_error = 'part lost while held: no contact with the part any more'
            self._fail_locating(state.stamp, self.last_error)
            self._locating = replace(self._locating, contact_count=0)

    def _open_tick(self, state: HardwareState) -> None:
        """End an opening when the jaws are open, or when the motor has stopped short of it."""
        result = self.modes.opening_result(state)
        if result is None:
            return
        if result == 'jaws open':
            self._locating = replace(self._locating, stage=IDLE, stage_name=stage_name(IDLE))
        # Stop driving the motor (it would creep on against its friction, or push on).
        self.modes.end_opening(result)
        self._cut_motor()

    def _end_grasp(self, job: GraspJob, code: int, message: str, error: str = '') -> None:
        """End ``job`` unsuccessfully: motor at 0 V, the stages at FAILED."""
        if self.controller.active:
            job.status = self.controller.cancel(self._state.stamp, message, code)
        self._cut_motor()
        self._fail_locating(self._state.stamp, message)
        self._complete(job, code, message, error or job.status.error or 'stopped')

    def _finish_stopped(self) -> None:
        """End the running grasp now if one was asked to stop (release's first step)."""
        job = self.requests.running
        if job is not None and job.stop is not None:
            self._end_grasp(job, *job.stop)

    def _complete(self, job: GraspJob, code: int, message: str, error: str = '') -> None:
        success = code == ERROR_NONE
        status = job.status
        start = job.start_stamp
        self.last_grasp_wall = time.perf_counter() - self._grasp_wall_start
        self.requests.finish(job)
        self._count('grasps')
        self._count('succeeded' if success else 'failed')
        if not success:
            self.last_error = message
        outcome = GraspOutcome(
            success=success, error_code=code, message=message,
            location_time=(status.location_time or 0.0) if success else 0.0,
            total_time=self._state.stamp - start if math.isfinite(start) else 0.0,
            final=self._locating, error='' if success else error, start_stamp=start,
            history=tuple(self.locator.machine.history))
        self._answer(job, outcome)

    def _never_started(self, job: GraspJob) -> GraspOutcome:
        """Return the outcome of a waiting grasp asked to stop before it started."""
        code, message = job.stop
        return GraspOutcome(success=False, error_code=code, message=message,
                            location_time=0.0, total_time=0.0, final=self._locating,
                            error='canceled')

    def _answer(self, job: GraspJob, outcome: GraspOutcome) -> None:
        finished = self._finished
        if finished is None:
            job.future.set_result(outcome)
        else:
            finished.append((job.future, outcome))

    def _fault(self, message: str, finished: list) -> TickOutput:
        """Latch a fault raised inside the tick: end the grasp, cut the motor."""
        self.fault = message
        self.last_error = f'fault in the control tick: {message}'
        job = self.requests.running
        self.controller.status = replace(self.controller.status, active=False, done=True,
                                         error_code=ERROR_HARDWARE, error='hardware')
        try:
            self.hardware.set_voltage(0.0)
        except Exception:  # noqa: B902 (the fault is latched already; the motor may be gone)
            self._set_mode('idle')
        else:
            # The motor is cut: let the mechanism come to rest (the backend steps again).
            self._set_mode('settling')
        self.modes.fail_opening(RuntimeError(f'fault while opening: {message}'))
        stamp = self._state.stamp
        self._locating = replace(self._locating, stamp=stamp, stage=FAILED,
                                 stage_name=stage_name(FAILED))
        if job is not None:
            self.requests.finish(job)
            self._count('grasps')
            self._count('failed')
            finished.append((job.future, GraspOutcome(
                success=False, error_code=ERROR_HARDWARE,
                message=f'hardware fault: {message}; call reset', location_time=0.0,
                total_time=stamp - job.start_stamp if math.isfinite(job.start_stamp) else 0.0,
                final=self._locating, error='hardware', start_stamp=job.start_stamp)))
        return TickOutput(state=self._state, locating=self._locating, stalled=False,
                          stepped=False, grasp_sample=False, stage_changed=True)

    # -- helpers -------------------------------------------------------------------------------

    def _grasp_config(self) -> GraspConfig:
        return self.grasp_config or self.settings.grasp_config(
            self.hardware.capabilities.supply_voltage)

    def _count(self, name: str) -> None:
        with self._counts_lock:
            self.counts[name] += 1

    def _fail_locating(self, stamp: float, reason: str) -> None:
        """End the grasp's stages at FAILED now (the locating state says so at once)."""
        self.locator.machine.fail(stamp, reason)
        self._locating = replace(self._locating, stamp=stamp, stage=FAILED,
                                 stage_name=stage_name(FAILED))

    def _cut_motor(self) -> None:
        self.hardware.set_voltage(0.0)
        if self.mode in ('holding', 'opening', 'grasping'):
            self._set_mode('settling')
        self.modes.end_opening('the opening was interrupted by stop, reset or a grasp')

    def _set_mode(self, mode: str) -> None:
        if self.modes.switch(mode, self._state.stamp):
            self._stall.reset()

    def _fire_armed(self) -> None:
        """Inject an armed fault once the running grasp has run long enough."""
        armed, job = self._armed, self.requests.running
        if armed is None or job is None or self.mode != 'grasping':
            return
        kind, duration, after = armed
        if self._state.stamp - job.start_stamp >= after - 1e-9:
            self._armed = None
            self._inject(kind, duration)

    def _inject(self, kind: str, duration: float) -> str:
        """Inject a simulated fault: a stuck tick on the loop's clock, the rest in the plant."""
        if kind == 'stuck_tick':
            self.clock.delay(duration)
            return (f'stuck_tick injected at t = {self._state.stamp:.3f} s: the next control '
                    f'tick comes {duration or STUCK_TICK:g} s late')
        return self.hardware.inject_fault(kind, duration)


def _follow(ended: Future, done: Future) -> None:
    """Give ``done`` the outcome of ``ended`` (its result or its exception)."""
    error = ended.exception()
    if error is not None:
        done.set_exception(error)
    else:
        done.set_result(ended.result())
