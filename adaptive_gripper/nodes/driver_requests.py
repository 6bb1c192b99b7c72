"""
The ``gripper_driver`` node's requests: the grasp action, ``locate``, the triggers, ``sim/*``.

:class:`DriverRequests` answers them on the driver's
:class:`~adaptive_gripper.control.loop.DriverLoop`; the node
(:class:`~adaptive_gripper.nodes.driver.GripperDriver`) creates the action server and the
services with its methods as callbacks, in a reentrant callback group. Each checks the
request, hands it to the loop and waits on the loop's :class:`concurrent.futures.Future` at
most a bounded wall time (cancel only queues its stop), then answers from what the loop
returned. It only translates between the interfaces' messages and the loop's requests: it
creates no ROS entity, so it runs (and is tested) on a loop without a node.
"""

from concurrent.futures import Future, TimeoutError as FutureTimeout
import contextlib
import math
import threading
import time
from typing import Any, Callable, Iterator

from adaptive_gripper.control.grasp import ERROR_CANCELED, ERROR_HARDWARE, ERROR_STOPPED
from adaptive_gripper.control.jobs import GraspGoal, GraspOutcome
from adaptive_gripper.control.loop import DriverLoop
from adaptive_gripper.hardware.interface import HardwareState, SIM_FAULTS
from adaptive_gripper.locating.locator import LocatingSnapshot
from adaptive_gripper.nodes.driver_topics import DriverTopics
from adaptive_gripper.ros import conversions
from adaptive_gripper.ros.goals import (check_adaptivity_area, goal_limits, GoalRefused,
                                        max_offset, validate_goal)
from adaptive_gripper.theory.jaw_design import RigidJawParams
from adaptive_gripper_interfaces.action import Grasp
from adaptive_gripper_interfaces.srv import InjectFault, Locate, SpawnPart
from rclpy.action import CancelResponse
from std_srvs.srv import Trigger

# Wall time a request waits for the control loop to take it (a stuck loop answers with this).
COMMAND_TIMEOUT = 5.0
RELEASE_TIMEOUT = 20.0
#: Wall time the requests in flight get to be answered by the loop once the driver shuts down.
SHUTDOWN_GRACE = 1.0
SHUTDOWN_MESSAGE = 'stopped: the driver is shutting down'
# A waiting request looks this often whether the driver is shutting down, s.
_WAIT_SLICE = 0.1


class ShuttingDown(RuntimeError):
    """The driver shut down before the control loop answered a request."""


class DriverRequests:
    """
    The driver's answers to its action and services; see the module.

    :param loop: the driver loop
    :param topics: the driver's topics (headers and locating messages of the results)
    :param wake: wakes the loop's control thread (a request waits for its next tick)
    :param logger: the node's logger
    :param pace: the loop's pace, x real time (0: as fast as possible): a grasp's wait allows
        for a slow simulation
    :param rigid_params: the rigid design's parameters (goals are checked against its
        adaptivity area), None for the adaptive design
    """

    def __init__(self, loop: DriverLoop, topics: DriverTopics, wake: Callable[[], None],
                 logger: Any, pace: float, rigid_params: 'RigidJawParams | None') -> None:
        """Answer on ``loop``."""
        self.loop = loop
        self.topics = topics
        self.wake = wake
        self.logger = logger
        self.pace = pace
        self.rigid_params = rigid_params
        # The shutdown state (end_requests) and the callbacks in flight.
        self._closing = threading.Event()
        self._closing_deadline = math.inf
        self._flights = 0
        self._flight_lock = threading.Lock()

    def _wait(self, future: Future, timeout: float, what: str) -> Any:
        """
        Wake the loop and wait for ``future`` at most ``timeout`` s of wall time.

        Once the driver shuts down (:meth:`end_requests`) the wait lasts at most
        SHUTDOWN_GRACE more.

        :raises RuntimeError: not answered in time (:class:`ShuttingDown` after a shutdown)
        """
        self.wake()
        deadline = time.monotonic() + timeout
        while True:
            now = time.monotonic()
            limit = min(deadline, self._closing_deadline) if self._closing.is_set() else deadline
            try:
                return future.result(max(0.0, min(_WAIT_SLICE, limit - now)))
            except FutureTimeout:
                if time.monotonic() < limit:
                    continue
                if self._closing.is_set():
                    raise ShuttingDown(f'{SHUTDOWN_MESSAGE} (the control loop did not {what} '
                                       f'in time)') from None
                raise RuntimeError(f'the control loop did not {what} within {timeout:g} s') \
                    from None

    @contextlib.contextmanager
    def _in_flight(self) -> Iterator[None]:
        """Count a request callback while it runs (shutdown waits until none is left)."""
        with self._flight_lock:
            self._flights += 1
        try:
            yield
        finally:
            with self._flight_lock:
                self._flights -= 1

    def end_requests(self) -> None:
        """
        Shutting down: end the active grasp (ERROR_STOPPED), cut the motor, refuse new goals.

        The goals in flight are answered by the loop at its next tick; a wait that the loop does
        not answer within SHUTDOWN_GRACE ends with ERROR_STOPPED as well.
        """
        self._closing_deadline = time.monotonic() + SHUTDOWN_GRACE
        self._closing.set()
        self.loop.stop(SHUTDOWN_MESSAGE)
        self.wake()

    def requests_idle(self) -> bool:
        """Return whether no request callback is running."""
        with self._flight_lock:
            return self._flights == 0

    def _validate(self, message: Any) -> GraspGoal:
        loop = self.loop
        limits = goal_limits(loop.hardware, loop.settings.max_current,
                             loop.settings.default_current, loop.settings.default_timeout)
        goal = validate_goal(message, limits)
        if self.rigid_params is not None:
            # the gap a: the part's spawn offset, or the default offset it would be spawned at
            offset = (loop.spawned[1] if loop.in_gripper(goal.part)
                      else loop.settings.default_offset)
            check_adaptivity_area(goal, offset, self.rigid_params)
        return goal

    def run_goal(self, message: Any, feedback: Any = None) -> Grasp.Result:
        """
        Run a goal; an unexpected error is the goal's answer (ERROR_HARDWARE), not a crash.

        Such an error ends the grasp it may have started and latches a fault (the loop's
        ``fail``): no grasp runs on with no goal to answer.
        """
        with self._in_flight():
            if self._closing.is_set():
                future: Future = Future()
                self.loop.refuse(future, ERROR_STOPPED, SHUTDOWN_MESSAGE)
                return self._result(future.result())
            submitted: list = []
            try:
                return self._run_valid_goal(message, feedback, submitted)
            except Exception as error:  # noqa: B902 (no exception may leave a callback)
                return self._internal_error(error, submitted)

    def _internal_error(self, error: Exception, submitted: list) -> Grasp.Result:
        """
        End the grasp an internal error left, latch the fault; return the goal's answer.

        The answer is ERROR_HARDWARE whatever the grasp had reached: the fault cuts the motor,
        so a part it had located is no longer clamped.
        """
        text = f'internal error in the driver: {type(error).__name__}: {error}'
        self.logger.error(f'goal failed inside the driver: {error!r}')
        try:
            self._wait(self.loop.fail(text), COMMAND_TIMEOUT, 'latch the fault')
            if submitted:
                self._wait(submitted[0], COMMAND_TIMEOUT, 'end the grasp')
        except Exception as second:  # noqa: B902 (the answer must still be sent)
            text = f'{text}; then: {second}'
        return Grasp.Result(success=False, error_code=ERROR_HARDWARE,
                            message=f'{text}; call reset')

    def _run_valid_goal(self, message: Any, feedback: Any, submitted: list) -> Grasp.Result:
        """Validate a goal, hand it to the loop and wait (bounded) until the loop ends it."""
        future: Future = Future()
        try:
            goal = self._validate(message)
        except GoalRefused as refused:
            self.loop.refuse(future, refused.code, refused.message)
            self.logger.warning(f'goal refused: {refused.message}')
            return self._result(future.result())
        future = self.loop.submit_grasp(goal, feedback)
        submitted.append(future)
        # The grasp's own timeout runs on the loop's clock: allow for a slow simulation.
        limit = goal.timeout / min(1.0, self.pace or 1.0) * 2.0 + 30.0
        try:
            outcome = self._wait(future, limit, 'end the grasp')
        except ShuttingDown as error:
            return Grasp.Result(success=False, error_code=ERROR_STOPPED, message=str(error))
        except RuntimeError as error:
            self.loop.stop_active(ERROR_HARDWARE, str(error))
            try:
                outcome = self._wait(future, COMMAND_TIMEOUT, 'end the grasp')
            except RuntimeError:
                return Grasp.Result(success=False, error_code=ERROR_HARDWARE,
                                    message=f'{error}: call reset')
        if not outcome.success:
            self.logger.warning(f'grasp ended: {outcome.message}')
        return self._result(outcome)

    def _result(self, outcome: GraspOutcome) -> Grasp.Result:
        header = self.topics.published_header(outcome.final)
        return Grasp.Result(success=outcome.success, error_code=outcome.error_code,
                            message=outcome.message, location_time=outcome.location_time,
                            total_time=outcome.total_time,
                            final_state=self.topics.locating(outcome.final, header))

    def execute(self, goal_handle: Any) -> Grasp.Result:
        def feedback(snapshot: LocatingSnapshot, state: HardwareState, elapsed: float) -> None:
            header = self.topics.header(state)
            goal_handle.publish_feedback(Grasp.Feedback(
                state=self.topics.locating(snapshot, header),
                motor=conversions.motor_to_msg(state.motor, header), elapsed=elapsed))
        result = self.run_goal(goal_handle.request, feedback)
        if result.success:
            goal_handle.succeed()
        elif goal_handle.is_cancel_requested:
            goal_handle.canceled()
        else:
            goal_handle.abort()
        return result

    def on_cancel(self, goal_handle: Any) -> CancelResponse:
        # Cut the motor at the next tick, not when the execute callback next wakes up.
        self.loop.stop_active(ERROR_CANCELED, 'canceled by the client')
        self.wake()
        return CancelResponse.ACCEPT

    def on_locate(self, request: Locate.Request, response: Locate.Response) -> Locate.Response:
        result = self.run_goal(request)
        for name in ('success', 'error_code', 'message', 'location_time', 'total_time',
                     'final_state'):
            setattr(response, name, getattr(result, name))
        return response

    def _trigger(self, response: Trigger.Response, future: Future, timeout: float,
                 what: str) -> Trigger.Response:
        with self._in_flight():
            try:
                response.message = str(self._wait(future, timeout, what))
                response.success = True
            except Exception as error:  # noqa: B902 (any failure is the answer, in words)
                response.success, response.message = False, str(error)
        return response

    def on_stop(self, request: Trigger.Request, response: Trigger.Response) -> Any:
        return self._trigger(response, self.loop.stop(), COMMAND_TIMEOUT, 'stop the motor')

    def on_reset(self, request: Trigger.Request, response: Trigger.Response) -> Any:
        return self._trigger(response, self.loop.reset(), COMMAND_TIMEOUT, 'reset')

    def release_outcome(self) -> str:
        """Open the jaws and wait (bounded); return the outcome in words ('jaws open')."""
        with self._in_flight():
            try:
                return str(self._wait(self.loop.release(), RELEASE_TIMEOUT, 'open the jaws'))
            except Exception as error:  # noqa: B902 (any failure is the answer, in words)
                return str(error)

    def stop_motor(self) -> None:
        """Cut the motor at the next tick (ending an opening), without waiting."""
        self.loop.stop()
        self.wake()

    def on_release(self, request: Trigger.Request, response: Trigger.Response) -> Any:
        self._trigger(response, self.loop.release(), RELEASE_TIMEOUT, 'open the jaws')
        response.success = response.success and response.message == 'jaws open'
        return response

    def on_spawn(self, request: SpawnPart.Request,
                 response: SpawnPart.Response) -> SpawnPart.Response:
        loop = self.loop
        try:
            part = conversions.part_from_msg(request.part)
            reach = max_offset(loop.hardware)
            if not (math.isfinite(request.offset) and 0.0 <= request.offset <= reach):
                raise ValueError(f'offset must be within [0, {reach:g}] m, got {request.offset}')
            if not math.isfinite(request.yaw):
                raise ValueError(f'yaw must be finite, got {request.yaw}')
        except Exception as error:  # noqa: B902 (any bad request is answered, in words)
            response.success, response.message = False, str(error)
            return response
        if loop.busy:
            response.success = False
            response.message = 'a grasp is running: stop or release it first'
            return response

        def spawn() -> str:
            loop.spawn(part, request.offset, request.yaw)
            return (f'spawned {part.preset or part.shape} at a = {request.offset * 1e3:.1f} mm, '
                    f'yaw {request.yaw:.3f} rad')
        self._trigger(response, loop.submit(spawn), COMMAND_TIMEOUT, 'spawn the part')
        if not response.success:
            response.message = f'cannot spawn: {response.message}'
        return response

    def on_inject(self, request: InjectFault.Request,
                  response: InjectFault.Response) -> InjectFault.Response:
        if request.fault not in SIM_FAULTS:
            response.success = False
            response.message = (f"unknown fault '{request.fault}': use one of "
                                f"{', '.join(SIM_FAULTS)}")
            return response
        try:
            what, stamp = self._wait(self.loop.inject_fault(request.fault, request.duration,
                                                            request.after),
                                     COMMAND_TIMEOUT, 'inject the fault')
        except Exception as error:  # noqa: B902 (a refused request is answered in words)
            response.success, response.message = False, f'cannot inject: {error}'
            return response
        response.success, response.message, response.stamp = True, what, float(stamp)
        self.logger.warning(f'fault injected: {what}')
        return response
