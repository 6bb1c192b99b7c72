"""
``adaptive-gripper grasp``: one grasp through the ROS action, with a live one-line progress.

The exit status is 0 only when the part is located (and clamped); 1 when the grasp fails, with
the driver's error code and message, or when the driver stops answering during the grasp (killed:
noticed within a few seconds, see :mod:`adaptive_gripper.ros.client`) or gives no result within
``--result-wait``; 2 for bad input; 130 after Ctrl-C and 143 after SIGTERM. Whichever way it ends
before the result, the goal is canceled first.
"""

import argparse
import math
import sys
from typing import Any, TextIO

from adaptive_gripper.cli.common import check_output_file, CliError
from adaptive_gripper.control.grasp import SCHEMES
from adaptive_gripper.parts import PRESETS
from adaptive_gripper.ros.client import (client_session, DriverGone, ERROR_NAMES, GripperClient,
                                         make_goal, preset_part)
from adaptive_gripper.signals import exit_status

HELP = 'grasp a part through the ROS action, with live progress'


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the options of ``grasp``."""
    parser.add_argument('--part', required=True, choices=sorted(PRESETS),
                        help="one of the paper's test parts")
    parser.add_argument('--scheme', choices=tuple(SCHEMES), default='basic',
                        help='basic (joint B free) or joint_b_fixed')
    parser.add_argument('--offset', type=float, default=None, metavar='A',
                        help='simulation: first place the part A m from the stop S')
    parser.add_argument('--yaw', type=float, default=0.0, metavar='PSI',
                        help='with --offset: the part yawed PSI rad about Z')
    parser.add_argument('--radius', type=float, default=0.0, metavar='R',
                        help='cylinder preset: another radius, m')
    parser.add_argument('--max-current', type=float, default=0.0, metavar='AMPS',
                        help='motor current limit, A (0: the driver default)')
    parser.add_argument('--timeout', type=float, default=0.0, metavar='S',
                        help='grasp timeout, s of driver time (0: the driver default)')
    parser.add_argument('--namespace', default='/gripper', help='the driver namespace')
    parser.add_argument('--wait', type=float, default=10.0, metavar='S',
                        help='how long to wait for the driver to appear, s')
    parser.add_argument('--result-wait', type=float, default=600.0, metavar='S',
                        help='how long to wait for the result, s of wall time (default 600)')
    parser.add_argument('--plot', metavar='FILE.png', default=None,
                        help='write the grasp timeline (stages, rank, current, position, gap)')


def progress_line(feedback: Any) -> str:
    """Return the one-line progress of a Grasp feedback: stage, rank, a, current, time."""
    state = feedback.state
    gap = state.distance_to_stop
    shown = f'{gap * 1e3:6.1f}' if math.isfinite(gap) else '     -'
    return (f'{state.stage_name or "-":<9} rank {state.rank}  '
            f'a {shown} mm  current {feedback.motor.current:5.2f} A  '
            f't {feedback.elapsed:6.2f} s')


class TimelineRecorder:
    """Collects the locating_state and motor_state samples of one grasp for ``--plot``."""

    def __init__(self, node: Any, namespace: str) -> None:
        """Subscribe to both topics (every sample)."""
        from adaptive_gripper_interfaces.msg import LocatingState, MotorState
        self.states: dict = {}
        self.motors: dict = {}
        prefix = namespace.rstrip('/')
        node.create_subscription(LocatingState, f'{prefix}/locating_state',
                                 lambda message: self.states.setdefault(_key(message), message),
                                 1000)
        node.create_subscription(MotorState, f'{prefix}/motor_state',
                                 lambda message: self.motors.setdefault(_key(message), message),
                                 1000)

    def plot(self, path: str, result: Any, title: str) -> None:
        """Write the timeline of the grasp that ended with ``result``."""
        from adaptive_gripper.plots.timeline import plot_timeline, TimelineSample
        end = _key(result.final_state)
        keys = sorted(key for key in self.states if key <= end and key in self.motors
                      and self.states[key].stage != 0)
        if not keys:
            raise CliError('no samples of the grasp arrived: nothing to plot')
        samples = [TimelineSample(time=(key - keys[0]) * 1e-9, stage=self.states[key].stage,
                                  rank=self.states[key].rank,
                                  current=self.motors[key].current,
                                  position=self.motors[key].position,
                                  distance=self.states[key].distance_to_stop) for key in keys]
        plot_timeline(samples, path, title, failed=not result.success)


def _key(message: Any) -> int:
    stamp = message.header.stamp
    return stamp.sec * 10**9 + stamp.nanosec


class Progress:
    """Prints progress in place on a terminal; elsewhere one line per stage change."""

    def __init__(self, stream: TextIO) -> None:
        """Write to ``stream``."""
        self.stream = stream
        self.live = stream.isatty()
        self.last_stage = None

    def update(self, feedback: Any) -> None:
        """Show one feedback message."""
        line = progress_line(feedback)
        if self.live:
            self.stream.write('\r' + line + '\033[K')
            self.stream.flush()
        elif feedback.state.stage != self.last_stage:
            self.stream.write(line + '\n')
        self.last_stage = feedback.state.stage

    def end(self) -> None:
        """Finish the progress line (once)."""
        if self.live:
            self.stream.write('\n')
            self.live = False


def check_arguments(args: argparse.Namespace) -> None:
    """Refuse bad numbers before anything is sent (ValueError naming the option)."""
    for name in ('radius', 'max_current', 'timeout', 'wait', 'result_wait', 'yaw'):
        value = getattr(args, name)
        if not math.isfinite(value) or (name != 'yaw' and value < 0.0):
            raise CliError(f'--{name.replace("_", "-")} must be finite and >= 0, got {value}')
    if args.offset is not None and not (math.isfinite(args.offset) and args.offset >= 0.0):
        raise CliError(f'--offset must be finite and >= 0 m, got {args.offset}')
    check_output_file(args.plot, '--plot', '.png')
    if args.radius and PRESETS[args.part].shape != 'cylinder':
        raise CliError(f'--radius applies to the cylinder preset C, not {args.part}')


def grasp(client: GripperClient, args: argparse.Namespace) -> int:
    """Spawn (if asked), grasp with live progress and print the result; return the exit status."""
    if not client.wait_for_driver(args.wait):
        raise CliError(f'no gripper_driver under {client.namespace} within {args.wait:g} s: '
                       'start one with `adaptive-gripper bringup`')
    part = preset_part(args.part)
    part.radius = args.radius
    if args.offset is not None:
        spawned = client.spawn(part, args.offset, args.yaw)
        if not spawned.success:
            raise CliError(f'cannot place the part: {spawned.message}')
    goal = make_goal(part, args.scheme, args.max_current, args.timeout)
    timeline = TimelineRecorder(client.node, client.namespace) if args.plot else None
    if timeline is not None:
        # the samples of the grasp's first ticks arrive only once the subscriptions matched
        client.spin_until(lambda: False, 0.5)
    progress = Progress(sys.stdout)
    # Any way out of this block before the result cancels the goal (GripperClient.goal).
    with client.goal(goal, progress.update) as run:
        try:
            result = run.result(args.result_wait)
        except KeyboardInterrupt as stop:
            progress.end()
            run.cancel()
            result = run.result(10.0)
            print(f'canceled: {result.message}')
            return exit_status(stop)
        except TimeoutError:
            progress.end()
            run.cancel()
            result = run.result(10.0)
            print(f'no result within --result-wait {args.result_wait:g} s: the goal is '
                  f'canceled ({result.message})')
            return 1
        finally:
            progress.end()
    if timeline is not None:
        client.spin_until(lambda: _key(result.final_state) in timeline.states, 2.0)
        timeline.plot(args.plot, result, f'{args.part} ({args.scheme}) through ROS: '
                      f'{result.message}')
        print(f'timeline written to {args.plot}')
    if result.success:
        print(f'located {args.part} ({args.scheme}): location time {result.location_time:.3f} s, '
              f'total {result.total_time:.3f} s, final stage {result.final_state.stage_name}')
        return 0
    print(f'failed: {ERROR_NAMES.get(result.error_code, result.error_code)}: {result.message}')
    return 1


def run(args: argparse.Namespace) -> int:
    """Run ``grasp``."""
    check_arguments(args)
    with client_session('adaptive_gripper_grasp', args.namespace) as client:
        try:
            return grasp(client, args)
        except (DriverGone, TimeoutError) as error:
            sys.stderr.write(f'adaptive-gripper grasp: failed: {error}\n')
            return 1
