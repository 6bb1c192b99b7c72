"""
The ``gripper_driver`` node: the hardware backend, the grasp action and the services.

Everything that touches the backend runs in the control tick, one tick at a time (a lock):
the tick steps the backend, publishes ``joint_states``, ``motor_state`` and ``contacts``
(and ``/clock`` when the simulation runs as fast as it can), carries out queued commands (spawn,
release, stop, reset) and drives the ONE grasp executor, :class:`adaptive_gripper.grasp.
GraspController`, with the estimator's latest ``locating_state``. The action's execute callback
and the ``locate`` service only validate a goal, hand it to the control loop as a
:class:`GraspJob` and wait for its result.

With ``sim.real_time_factor`` 0 the loop runs in lock-step with the estimator during a grasp:
it steps as soon as the ``locating_state`` of the last published contacts is back (or after
``estimator_timeout`` s of wall time), so every contacts sample gets its locating state and the
grasp runs as fast as the machine allows. Every stamp is then simulation time, published on
``/clock`` (neither node reads its own ROS clock, so neither needs to subscribe to it).
Otherwise, and between grasps (opening the jaws included), a wall-clock timer paces the loop;
with a real-time factor other than 0 the stamps are the node's clock.
"""

from dataclasses import dataclass, field
import math
import threading
import time
from typing import Any, Callable

from adaptive_gripper.grasp import GraspConfig, GraspController, GraspStatus
from adaptive_gripper.hardware.interface import HardwareError, HardwareState
from adaptive_gripper.parts import PartSpec
from adaptive_gripper.ros import conversions
from adaptive_gripper.ros.backend import create_backend, goal_limits, jaws_open, max_offset
from adaptive_gripper.ros.goals import GoalRefused, part_extent, validate_goal, ValidGoal
from adaptive_gripper.ros.parameters import declare_all, ParameterSpec
from adaptive_gripper.ros.spin import spin_node
from adaptive_gripper.theory import rigid_jaw
from adaptive_gripper_interfaces.action import Grasp
from adaptive_gripper_interfaces.msg import ContactArray, LocatingState, MotorState
from adaptive_gripper_interfaces.srv import Locate, SpawnPart
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rclpy.action import ActionServer, CancelResponse, GoalResponse
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup, ReentrantCallbackGroup
from rclpy.clock import Clock, ClockType
from rclpy.executors import MultiThreadedExecutor
from rclpy.node import Node
from rosgraph_msgs.msg import Clock as ClockMessage
from sensor_msgs.msg import JointState
from std_msgs.msg import Header
from std_srvs.srv import Trigger


NAMESPACE = '/gripper'
ERROR = Grasp.Result
# What the controller sees until the estimator's first state of the grasp arrives.
APPROACHING = LocatingState(stage=LocatingState.STAGE_APPROACH, stage_name='APPROACH',
                            distance_to_stop=math.nan, source='contacts')
# An opening motor slower than this (rad/s) for this long (s) short of open is blocked.
OPEN_BLOCKED_SPEED = 0.01
OPEN_BLOCKED_TIME = 1.5

PARAMETERS = [
    ParameterSpec('backend', 'simulation', 'hardware backend', choices=('simulation',),
                  read_only=True),
    ParameterSpec('design', 'adaptive', 'mechanism: the adaptive jaw (Section 3.2) or the rigid '
                  'non-parallel jaw (Section 3.1)', choices=('adaptive', 'rigid'), read_only=True),
    ParameterSpec('control_rate', 250.0, 'control loop rate, Hz (backend steps per second of '
                  'backend time)', minimum=200.0, maximum=2000.0, read_only=True),
    ParameterSpec('supply_voltage', 12.0, 'motor voltage while closing and clamping, V',
                  minimum=0.5, maximum=48.0),
    ParameterSpec('default_current', 2.0, 'current limit of a goal that asks for 0 A, A',
                  minimum=0.05, maximum=100.0),
    ParameterSpec('max_current', 10.0, 'largest current limit a goal may ask for, A (the '
                  "paper's prototype: 10 A)", minimum=0.05, maximum=100.0),
    ParameterSpec('default_timeout', 30.0, 'timeout of a goal that asks for 0 s, s (backend '
                  'time)', minimum=0.1, maximum=3600.0),
    ParameterSpec('goal_policy', 'reject', 'a goal arriving during a grasp: reject it with '
                  'ERROR_BUSY, or preempt (cancel) the active grasp',
                  choices=('reject', 'preempt')),
    ParameterSpec('stall_window', 0.3, 'stall: current held at the limit without progress for '
                  'this long, s', minimum=0.01, maximum=60.0),
    ParameterSpec('feedback_rate', 25.0, 'grasp action feedback rate, Hz (at least 20)',
                  minimum=20.0, maximum=1000.0),
    ParameterSpec('estimator_timeout', 1.0, 'sim.real_time_factor 0: wall time to wait for the '
                  'locating_state of a contacts sample before stepping on (a guard against a '
                  'stalled estimator: waiting keeps runs the same whatever the load), s',
                  minimum=0.001, maximum=10.0),
    ParameterSpec('frame_id', 'gripper', 'frame of contacts and locating states (the gripper '
                  'frame: origin at the basing stop S)', read_only=True),
    ParameterSpec('joint_prefix', '', 'prefix of the joint names on joint_states',
                  read_only=True),
    ParameterSpec('rigid.params_file', '', 'rigid design: YAML file of the Section 3.1 '
                  "parameters ('': the paper's example)", read_only=True),
    ParameterSpec('sim.real_time_factor', 1.0, 'simulation speed: 1 real time, 0 as fast as '
                  'possible (the node then publishes /clock)', minimum=0.0, maximum=100.0,
                  read_only=True),
    ParameterSpec('sim.default_offset', 0.03, 'a goal whose part is not in the gripper spawns '
                  'it this far from the stop S, m', minimum=0.0, maximum=1.0),
    ParameterSpec('sim.default_yaw', 0.0, 'and yawed by this angle about Z, rad',
                  minimum=-math.pi, maximum=math.pi),
]


def _check_currents(values: dict) -> 'str | None':
    if values['default_current'] > values['max_current']:
        return (f"default_current {values['default_current']:g} A exceeds max_current "
                f"{values['max_current']:g} A")
    return None


@dataclass
class GraspJob:
    """
    One grasp handed from a goal (action or service) to the control loop.

    ``stop`` holds (error code, message) once a cancel, stop, preemption or release asks the loop
    to end the grasp; the loop cuts the motor at its next tick. ``result`` is filled and ``done``
    set when the grasp has ended. ``phase``: 'new', 'placing' (simulation: the goal's part is
    spawned unless it is in the gripper), 'activating' (waiting for the estimator's reset),
    'running'.
    """

    goal: ValidGoal
    feedback: 'Callable[[Grasp.Feedback], None] | None' = None
    stop: 'tuple[int, str] | None' = None
    result: 'Grasp.Result | None' = None
    done: threading.Event = field(default_factory=threading.Event)
    phase: str = 'new'
    activation: Any = None
    activation_sent: float = 0.0
    first_stamp: float = 0.0
    status: GraspStatus = field(default_factory=GraspStatus)


class GripperDriver(Node):
    """The gripper driver node (``gripper_driver``, namespace ``/gripper`` by default)."""

    def __init__(self, **kwargs: Any) -> None:
        """Declare parameters, create the backend, publishers, services, action and timers."""
        kwargs.setdefault('namespace', NAMESPACE)
        super().__init__('gripper_driver', **kwargs)
        declare_all(self, PARAMETERS, _check_currents)
        self.real_time_factor = self._param('sim.real_time_factor')
        self.fast = self.real_time_factor == 0.0
        self._period = 1.0 / self._param('control_rate')
        self._frame = self._param('frame_id')
        self._prefix = self._param('joint_prefix')
        self._simulation = self._param('backend') == 'simulation'

        self.backend = create_backend(self._param('backend'), self._param('design'))
        self.controller = GraspController(self.backend, self._grasp_config())
        self._rigid_params = (rigid_jaw.load_params(self._param('rigid.params_file') or None)
                              if self.backend.design == 'rigid' else None)
        self._lock = threading.Lock()
        self._job: 'GraspJob | None' = None
        self._commands: list[tuple[Callable[[], Any], threading.Event, list]] = []
        self._locating = LocatingState()
        self._state: 'HardwareState | None' = self.backend.read()
        self._awaiting: 'int | None' = None
        self._awaiting_since = 0.0
        self._spawned: 'tuple[PartSpec, float] | None' = None
        self._opening = False
        self._open_blocked_since: 'float | None' = None
        self._open_result = ''
        self._stall_since: 'float | None' = None
        self._ticks = 0
        self._overruns = 0
        self._lockstep_timeouts = 0
        self._last_tick_wall: 'float | None' = None
        self._counts = {'grasps': 0, 'succeeded': 0, 'failed': 0, 'refused': 0}
        self._last_error = ''

        # The tick runs from the timer or, in lock-step, from the locating_state callback; a lock
        # (not one callback group) keeps it single, so a busy group never makes the executor spin.
        self._tick_lock = threading.Lock()
        timer_group = MutuallyExclusiveCallbackGroup()
        locating_group = MutuallyExclusiveCallbackGroup()
        requests = ReentrantCallbackGroup()
        self.joint_pub = self.create_publisher(JointState, 'joint_states', 10)
        self.motor_pub = self.create_publisher(MotorState, 'motor_state', 10)
        self.contacts_pub = self.create_publisher(ContactArray, 'contacts', 1000)
        self.diagnostics_pub = self.create_publisher(DiagnosticArray, '/diagnostics', 10)
        self.clock_pub = self.create_publisher(ClockMessage, '/clock', 10) if self.fast else None
        self.create_subscription(LocatingState, 'locating_state', self._on_locating, 50,
                                 callback_group=locating_group)
        self.estimator = {phase: self.create_client(Trigger, f'locating/{phase}',
                                                    callback_group=locating_group)
                          for phase in ('start', 'fail', 'release', 'idle')}

        self.action_server = ActionServer(
            self, Grasp, 'grasp', execute_callback=self._execute,
            goal_callback=lambda goal: GoalResponse.ACCEPT,
            cancel_callback=self._on_cancel, callback_group=requests)
        self.create_service(Locate, 'locate', self._on_locate, callback_group=requests)
        self.create_service(Trigger, 'stop', self._on_stop, callback_group=requests)
        self.create_service(Trigger, 'release', self._on_release, callback_group=requests)
        self.create_service(Trigger, 'reset', self._on_reset, callback_group=requests)
        if self._simulation:
            self.create_service(SpawnPart, 'sim/spawn_part', self._on_spawn,
                                callback_group=requests)

        steady = Clock(clock_type=ClockType.STEADY_TIME)
        period = self._period if self.fast else self._period / self.real_time_factor
        self.control_timer = self.create_timer(period, self._on_timer,
                                               callback_group=timer_group, clock=steady)
        self.diagnostics_timer = self.create_timer(1.0, self._publish_diagnostics,
                                                   callback_group=MutuallyExclusiveCallbackGroup(),
                                                   clock=steady)
        self.get_logger().info(
            f'{self.backend.design} gripper on the {self._param("backend")} backend, '
            f'{1.0 / self._period:g} Hz control, real-time factor {self.real_time_factor:g}')

    def _param(self, name: str) -> Any:
        return self.get_parameter(name).value

    def _grasp_config(self) -> GraspConfig:
        return GraspConfig(close_voltage=self._param('supply_voltage'),
                           current_limit=self._param('default_current'),
                           timeout=self._param('default_timeout'),
                           stall_time=self._param('stall_window'))

    # -- control loop (one tick at a time, under the tick lock) -----------------------------

    def _on_timer(self) -> None:
        if self._awaiting is not None:
            if time.monotonic() - self._awaiting_since < self._param('estimator_timeout'):
                return
            self._lockstep_timeouts += 1
        self._try_tick()

    def _on_locating(self, message: LocatingState) -> None:
        self._locating = message
        if self._answered():
            self._try_tick()

    def _answered(self) -> bool:
        """Return whether the locating_state of the awaited contacts sample is in."""
        stamp = self._locating.header.stamp
        return self._awaiting == stamp.sec * 10**9 + stamp.nanosec

    def _try_tick(self) -> None:
        # Whoever holds the lock ticks again if the awaited answer came in during its tick.
        while self._tick_lock.acquire(blocking=False):
            try:
                self._tick()
            finally:
                self._tick_lock.release()
            if not self._answered():
                return

    def _tick(self) -> None:
        """Step the backend one control period, publish, run commands and the grasp."""
        start = time.monotonic()
        if (not self.fast and self._last_tick_wall is not None
                and start - self._last_tick_wall > 1.5 * self._period / self.real_time_factor):
            self._overruns += 1
        self._last_tick_wall = start
        self._awaiting = None
        self._run_commands()
        try:
            state = self.backend.step(self._period)
        except HardwareError as error:
            self._hardware_failure(str(error))
            return
        self._state = state
        self._ticks += 1
        header = Header(stamp=self._stamp(state), frame_id=self._frame)
        if self.fast and self._job is not None and self.estimator['start'].service_is_ready():
            # Set before the contacts go out: the answer may come back before this tick ends.
            self._awaiting = header.stamp.sec * 10**9 + header.stamp.nanosec
            self._awaiting_since = time.monotonic()
        if self.clock_pub is not None:
            self.clock_pub.publish(ClockMessage(clock=header.stamp))
        self.joint_pub.publish(conversions.joint_state_to_msg(state, header, self._prefix))
        motor = conversions.motor_to_msg(state.motor, header, self._track_stall(state))
        self.motor_pub.publish(motor)
        self.contacts_pub.publish(conversions.contacts_to_msg(state.contacts, header))
        job = self._job
        if job is not None:
            self._advance(job, state, motor)
        if self._opening:
            self._follow_opening(state)

    def _follow_opening(self, state: HardwareState) -> None:
        """End an opening when the jaws are open, or when the motor has stopped short of it."""
        blocked = abs(state.motor.velocity) < OPEN_BLOCKED_SPEED
        if not blocked:
            self._open_blocked_since = None
        elif self._open_blocked_since is None:
            self._open_blocked_since = state.stamp
        if jaws_open(state):
            self._open_result = 'jaws open'
        elif blocked and state.stamp - self._open_blocked_since >= OPEN_BLOCKED_TIME:
            self._open_result = (f'the jaws stopped {state.motor.position:.3f} rad short of open: '
                                 'something blocks them; call release again or reset')
        else:
            return
        # Stop driving the motor (it would creep on against its friction, or push on).
        self.backend.set_voltage(0.0)
        self._opening = False
        self._call_estimator('idle')

    def _stamp(self, state: HardwareState) -> Any:
        if self.fast:
            return conversions.stamp(state.stamp)
        return self.get_clock().now().to_msg()

    def _track_stall(self, state: HardwareState) -> bool:
        """Return whether the current is held at the limit without progress (stall window)."""
        motor = state.motor
        if not (motor.limiting and abs(motor.velocity) < self.controller.config.stall_speed):
            self._stall_since = None
            return False
        if self._stall_since is None:
            self._stall_since = state.stamp
        return state.stamp - self._stall_since >= self._param('stall_window')

    def _run_commands(self) -> None:
        with self._lock:
            commands, self._commands = self._commands, []
        for command, done, reply in commands:
            try:
                reply.append(command())
            except (HardwareError, ValueError) as error:
                reply.append(error)
            done.set()

    def _call_estimator(self, phase: str) -> Any:
        client = self.estimator[phase]
        return client.call_async(Trigger.Request()) if client.service_is_ready() else None

    def _advance(self, job: GraspJob, state: HardwareState, motor: MotorState) -> None:
        """Carry one grasp forward by one tick: prepare, start, run, stop or finish."""
        if job.stop is not None:
            if self.controller.active:
                job.status = self.controller.cancel(state.stamp, job.stop[1], job.stop[0])
            else:
                self.backend.set_voltage(0.0)
            self._finish(job, job.stop[0], job.stop[1])
            return
        if job.phase != 'running':
            self._prepare(job, state)
            return
        fresh = conversions.seconds(self._locating.header.stamp) >= job.first_stamp
        job.status = self.controller.tick(state, self._locating if fresh else APPROACHING)
        every = max(1, round(1.0 / (self._period * self._param('feedback_rate'))))
        if job.feedback is not None and self._ticks % every == 0:
            job.feedback(Grasp.Feedback(state=self._locating if fresh else APPROACHING,
                                        motor=motor, elapsed=job.status.elapsed))
        if job.status.done:
            self._finish(job, job.status.error_code, job.status.message)

    def _prepare(self, job: GraspJob, state: HardwareState) -> None:
        """Before the grasp: place the part (simulation), reset the estimator, then start."""
        if job.phase == 'new':
            if not self.estimator['start'].service_is_ready():
                self._finish(job, ERROR.ERROR_HARDWARE, 'the locating_estimator node is not '
                             'running: start both nodes with `adaptive-gripper bringup`')
                return
            job.phase = 'placing'
        if job.phase == 'placing':
            if self._simulation and not self._part_in_gripper(job.goal.part):
                self._spawn(job.goal.part, self._param('sim.default_offset'),
                            self._param('sim.default_yaw'))
            job.activation = self._call_estimator('start')
            job.activation_sent = time.monotonic()
            job.phase = 'activating'
            return
        if not job.activation.done():
            if time.monotonic() - job.activation_sent > 5.0:
                self._finish(job, ERROR.ERROR_HARDWARE, 'the locating_estimator did not '
                             'answer: check that it runs in the same namespace')
            return
        try:
            self._opening = False
            self.controller.config = self._grasp_config()
            job.status = self.controller.start(job.goal.scheme, job.goal.max_current,
                                               job.goal.timeout, stamp=state.stamp)
        except ValueError as error:
            self._finish(job, ERROR.ERROR_INVALID_GOAL, f'the grasp could not start: {error}')
            return
        # Locating states computed before the estimator's reset belong to the previous grasp.
        job.first_stamp = conversions.seconds(self._stamp(state))
        job.phase = 'running'

    def _part_in_gripper(self, part: PartSpec) -> bool:
        return self._spawned is not None and conversions.same_part(self._spawned[0], part)

    def _spawn(self, part: PartSpec, offset: float, yaw: float) -> None:
        # A fresh mechanism (open, joint B free, no part): repeated grasps repeat fresh ones.
        self.backend.reset()
        self._opening = False
        self.backend.spawn_part(part, offset, yaw)
        self._spawned = (part, offset)

    def _finish(self, job: GraspJob, code: int, message: str) -> None:
        success = code == ERROR.ERROR_NONE
        if not success:
            self.backend.set_voltage(0.0)
            self._opening = False
            if job.phase == 'running':
                self._call_estimator('fail')
        result = Grasp.Result(success=success, error_code=code, message=message,
                              final_state=self._locating,
                              location_time=job.status.location_time or 0.0,
                              total_time=job.status.elapsed)
        with self._lock:
            self._counts['grasps'] += 1
            self._counts['succeeded' if success else 'failed'] += 1
            if not success:
                self._last_error = message
            if self._job is job:
                self._job = None
        job.result = result
        job.done.set()

    def _hardware_failure(self, message: str) -> None:
        self.get_logger().error(f'backend: {message}')
        job = self._job
        if job is not None:
            self._finish(job, ERROR.ERROR_HARDWARE, f'hardware fault: {message}; call reset')

    def _publish_diagnostics(self) -> None:
        state = self._state
        with self._lock:
            counts = dict(self._counts)
            active = self._job is not None
            last_error = self._last_error
        faults = state.faults if state is not None else ()
        status = DiagnosticStatus(name=f'{self.get_namespace().strip("/")}/gripper_driver',
                                  hardware_id=f'{self._param("backend")}:{self.backend.design}')
        if faults:
            status.level, status.message = DiagnosticStatus.ERROR, '; '.join(faults)
        elif self._overruns:
            status.level = DiagnosticStatus.WARN
            status.message = f'{self._overruns} control-loop overruns'
        else:
            status.level = DiagnosticStatus.OK
            status.message = 'grasping' if active else 'idle'
        motor = state.motor
        values = {
            'motor_current': motor.current, 'motor_voltage': motor.voltage,
            'current_limit': motor.current_limit, 'fault': '; '.join(faults) or 'none',
            'grasp_active': active, 'grasps': counts['grasps'],
            'grasps_succeeded': counts['succeeded'], 'grasps_failed': counts['failed'],
            'goals_refused': counts['refused'], 'last_error': last_error or 'none',
            'control_overruns': self._overruns, 'control_ticks': self._ticks,
            'lockstep_timeouts': self._lockstep_timeouts,
            'backend_time': state.stamp, 'real_time_factor': self.real_time_factor,
        }
        status.values = [KeyValue(key=key, value=f'{value:.6g}' if isinstance(value, float)
                                  else str(value)) for key, value in values.items()]
        self.diagnostics_pub.publish(DiagnosticArray(header=Header(stamp=self._stamp(state)),
                                                     status=[status]))

    # -- requests (reentrant callback group) -------------------------------------------------

    def _command(self, command: Callable[[], Any], timeout: float = 5.0) -> Any:
        """Run ``command`` in the control loop (where the backend lives) and return its value."""
        done = threading.Event()
        reply: list = []
        with self._lock:
            self._commands.append((command, done, reply))
        if not done.wait(timeout):
            raise HardwareError('the control loop did not run the command in time')
        if isinstance(reply[0], Exception):
            raise reply[0]
        return reply[0]

    def _validate(self, message: Any) -> ValidGoal:
        limits = goal_limits(self.backend, self._param('max_current'),
                             self._param('default_current'), self._param('default_timeout'))
        goal = validate_goal(message, limits)
        if self._rigid_params is not None:
            self._check_adaptivity_area(goal)
        return goal

    def _check_adaptivity_area(self, goal: ValidGoal) -> None:
        """
        Rigid design: refuse a part outside the adaptivity area (Section 3.1) before moving.

        The part's radius is half its extent across the axis (a prism by its circumscribing
        cylinder); the gap a is its spawn offset, or the default offset it would be spawned at.
        """
        spawned = self._spawned
        in_gripper = spawned is not None and conversions.same_part(spawned[0], goal.part)
        offset = spawned[1] if in_gripper else self._param('sim.default_offset')
        radius = 0.5 * part_extent(goal.part)
        if not bool(rigid_jaw.inside(radius, offset, goal.part.length, self._rigid_params)):
            raise GoalRefused(
                ERROR.ERROR_OUTSIDE_ADAPTIVITY_AREA,
                f'R = {radius * 1e3:.1f} mm, a = {offset * 1e3:.1f} mm, l = '
                f'{goal.part.length * 1e3:.1f} mm lies outside the adaptivity area of the rigid '
                'jaw (Section 3.1, see `adaptive-gripper analyze`): use the adaptive design or '
                'a part inside the area')

    def _run_goal(self, message: Any, feedback: 'Callable[[Grasp.Feedback], None] | None',
                  cancelled: Callable[[], bool]) -> Grasp.Result:
        """Validate a goal, hand it to the control loop and wait until it ends."""
        try:
            goal = self._validate(message)
        except GoalRefused as refused:
            return self._refuse(refused.code, refused.message)
        job = GraspJob(goal=goal, feedback=feedback)
        with self._lock:
            active = self._job
            if active is None:
                self._job = job
            elif self._param('goal_policy') == 'preempt':
                active.stop = active.stop or (ERROR.ERROR_CANCELED, 'preempted by a newer goal')
        if active is not None:
            if self._param('goal_policy') == 'reject':
                return self._refuse(ERROR.ERROR_BUSY, 'a grasp is already running: wait for '
                                    'it to end, cancel it, or call stop (goal_policy is reject)')
            active.done.wait(5.0)
            with self._lock:
                if self._job is not None:
                    busy = True
                else:
                    busy, self._job = False, job
            if busy:
                return self._refuse(ERROR.ERROR_BUSY, 'the preempted grasp did not end in time')
        while not job.done.wait(self._period):
            if cancelled() and job.stop is None:
                job.stop = (ERROR.ERROR_CANCELED, 'canceled by the client')
        return job.result

    def _refuse(self, code: int, message: str) -> Grasp.Result:
        with self._lock:
            self._counts['refused'] += 1
        self.get_logger().warning(f'goal refused: {message}')
        return Grasp.Result(success=False, error_code=code, message=message,
                            final_state=self._locating)

    def _execute(self, goal_handle: Any) -> Grasp.Result:
        result = self._run_goal(goal_handle.request, goal_handle.publish_feedback,
                                lambda: goal_handle.is_cancel_requested)
        if result.success:
            goal_handle.succeed()
        elif goal_handle.is_cancel_requested:
            goal_handle.canceled()
        else:
            goal_handle.abort()
        return result

    def _on_cancel(self, goal_handle: Any) -> CancelResponse:
        # Cut the motor at the next tick, not when the execute callback next wakes up.
        self._stop_active(ERROR.ERROR_CANCELED, 'canceled by the client')
        return CancelResponse.ACCEPT

    def _on_locate(self, request: Locate.Request, response: Locate.Response) -> Locate.Response:
        result = self._run_goal(request, None, lambda: False)
        for name in ('success', 'error_code', 'message', 'location_time', 'total_time',
                     'final_state'):
            setattr(response, name, getattr(result, name))
        return response

    def _stop_active(self, code: int, message: str) -> bool:
        with self._lock:
            job = self._job
            if job is not None and job.stop is None:
                job.stop = (code, message)
        return job is not None

    def _trigger(self, response: Trigger.Response, command: Callable[[], str]) -> Any:
        try:
            response.message = self._command(command)
            response.success = True
        except HardwareError as error:
            response.success, response.message = False, str(error)
        return response

    def _on_stop(self, request: Trigger.Request, response: Trigger.Response) -> Any:
        active = self._stop_active(ERROR.ERROR_STOPPED, 'stopped by the stop service')

        def stop() -> str:
            self._opening = False
            self.backend.set_voltage(0.0)
            return 'motor at 0 V' + (', grasp aborted' if active else '')
        return self._trigger(response, stop)

    def _on_release(self, request: Trigger.Request, response: Trigger.Response) -> Any:
        job = self._job
        if self._stop_active(ERROR.ERROR_STOPPED, 'ended by the release service'):
            # The grasp's end cuts the motor: open only after it.
            job.done.wait(5.0)

        def release() -> str:
            # Open with the driver's full current: a grasp's own limit may not break a clamp.
            self.backend.set_current_limit(self._param('max_current'))
            self.backend.open()
            self._opening = True
            self._open_blocked_since = None
            self._open_result = ''
            self._call_estimator('release')
            return 'opening'
        self._trigger(response, release)
        if not response.success:
            return response
        deadline = time.monotonic() + 20.0
        while self._opening and time.monotonic() < deadline:
            time.sleep(self._period)
        response.success = self._open_result == 'jaws open'
        response.message = self._open_result or (
            'the jaws did not open within 20 s' if self._opening
            else 'the opening was interrupted by stop, reset or a new grasp')
        return response

    def _on_reset(self, request: Trigger.Request, response: Trigger.Response) -> Any:
        self._stop_active(ERROR.ERROR_STOPPED, 'ended by the reset service')

        def reset() -> str:
            self.backend.set_voltage(0.0)
            self.backend.clear_faults()
            self._overruns = 0
            return 'faults cleared, motor at 0 V'
        return self._trigger(response, reset)

    def _on_spawn(self, request: SpawnPart.Request,
                  response: SpawnPart.Response) -> SpawnPart.Response:
        try:
            part = conversions.part_from_msg(request.part)
            if not (math.isfinite(request.offset) and 0.0 <= request.offset
                    <= max_offset(self.backend)):
                raise ValueError(f'offset must be within [0, {max_offset(self.backend):g}] m, '
                                 f'got {request.offset}')
            if not math.isfinite(request.yaw):
                raise ValueError(f'yaw must be finite, got {request.yaw}')
        except ValueError as error:
            response.success, response.message = False, str(error)
            return response
        if self._job is not None:
            response.success = False
            response.message = 'a grasp is running: stop or release it first'
            return response

        def spawn() -> str:
            self._spawn(part, request.offset, request.yaw)
            return (f'spawned {part.preset or part.shape} at a = {request.offset * 1e3:.1f} mm, '
                    f'yaw {request.yaw:.3f} rad')
        try:
            response.message = self._command(spawn)
            response.success = True
        except (HardwareError, ValueError) as error:
            response.success, response.message = False, f'cannot spawn: {error}'
        return response

    def destroy_node(self) -> None:
        """Cut the motor, release the backend, then destroy the node."""
        try:
            self.backend.set_voltage(0.0)
        finally:
            self.backend.close()
            self.action_server.destroy()
            super().destroy_node()


def main(args: 'list[str] | None' = None) -> None:
    """Run the driver alone (``ros2 run adaptive_gripper gripper_driver``)."""
    spin_node(GripperDriver, lambda: MultiThreadedExecutor(num_threads=8), args)
