"""
``adaptive-gripper bringup``: both nodes in one process, on the backend of their parameters.

What starts is :mod:`adaptive_gripper.ros.bringup_description`, as the launch file starts it:
the nodes read ``config/gripper_driver.yaml`` and ``config/locating_estimator.yaml``; ROS
arguments after ``--ros-args`` go to rcl as they are, after those files, and so override them,
e.g. ``adaptive-gripper bringup --ros-args -p sim.real_time_factor:=0.0``; the options
(``--backend``, ``--design``, ``--real-time-factor``) win over both. A ``-p`` rule sets the
parameter of that name on every node of the process that has it. SIGINT and SIGTERM stop
the process cleanly and within a few seconds: the active goal is aborted with ERROR_STOPPED, the
motor goes to 0 V, the nodes are destroyed, the context shut down, exit status 0. A bring-up
that finds a driver already answering in its namespace on its ROS domain does not start (one
line, exit status 2; :mod:`adaptive_gripper.ros.presence`).
"""

import argparse
import contextlib
import os
import re
import signal
import sys
import tempfile
from typing import Iterator

from adaptive_gripper.cli.bringup_process import PARENT_VARIABLE, READY_LINE
from adaptive_gripper.cli.common import CliError
from adaptive_gripper.hardware.interface import HardwareError
from adaptive_gripper.nodes import driver, estimator
from adaptive_gripper.nodes.driver import check_parameters, GripperDriver, NAMESPACE
from adaptive_gripper.ros.bringup_description import driver_overrides, OPTIONS, PARAMETER_FILES
from adaptive_gripper.ros.config import node_parameter_args
from adaptive_gripper.ros.presence import claim_driver
from adaptive_gripper.ros.spin import spin_until_stopped, stop_nodes
from adaptive_gripper.signals import die_with_parent, StopSignals
import rclpy
from rclpy.context import Context
from rclpy.exceptions import ParameterException
from rclpy.executors import MultiThreadedExecutor
from rclpy.parameter import Parameter
from rclpy.signals import SignalHandlerOptions


HELP = 'both ROS nodes in one process (the backend of their parameters: simulation by default)'


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the options of ``bringup`` (the bring-up description's, as the launch file's)."""
    for name, (parameter, kind, description) in OPTIONS.items():
        parser.add_argument(f'--{name.replace("_", "-")}', dest=name, type=kind, default=None,
                            metavar=parameter.rpartition('.')[2].upper(),
                            help=f'{description}; the driver parameter {parameter}')
    parser.add_argument('--ros-args', dest='ros_args', nargs=argparse.REMAINDER, default=[],
                        help='ROS arguments, as rcl takes them (remappings, -p name:=value, '
                             '--params-file FILE)')


def ros_arguments(args: argparse.Namespace) -> list[str]:
    """
    Return the full ROS argument list: the shipped files, then the user's arguments as given.

    The user's ``-p`` rules are only read, not rewritten: a parameter no node of the bring-up
    has, or a rule for one node (rcl applies ``node:name:=value`` to a node in the root
    namespace only, and these run in one), is refused with what to write instead.

    :raises CliError: such a rule (one line)
    """
    user = [item for item in args.ros_args if item != '--ros-args']
    for index, item in enumerate(user[:-1]):
        if item in ('-p', '--param'):
            _check_rule(user[index + 1])
    return ['--ros-args', *node_parameter_args(*PARAMETER_FILES), *user]


def _check_rule(rule: str) -> None:
    """Refuse a ``-p`` rule that names no parameter of the bring-up, or names a node."""
    names, separator, _ = rule.partition(':=')
    if not separator:
        raise CliError(f'-p {rule}: expected name:=value')
    node, _, name = names.rpartition(':')
    known = {spec.name for node in (driver, estimator) for spec in node.PARAMETERS}
    if node:
        raise CliError(f'-p {rule}: rcl applies a rule for one node only to a node in the root '
                       f'namespace, and these run in one: give -p {name}:=... (each node of '
                       'the process takes the parameters it has) or a --params-file with a '
                       f'section /**/{node.strip("/").split("/")[-1]}')
    if name not in known:
        raise CliError(f"-p {rule}: no node of the bring-up has a parameter '{name}'")


def option_overrides(args: argparse.Namespace) -> 'list[Parameter]':
    """Return the driver parameters set by the options (they win over files and -p)."""
    values = driver_overrides({name: getattr(args, name) for name in OPTIONS})
    return [Parameter(name, value=value) for name, value in values.items()]


@contextlib.contextmanager
def _stderr_kept() -> Iterator[list]:
    """
    Hold what C code writes on stderr meanwhile; write it out after, unless the list is cleared.

    rcl logs its own line before it raises on a bad argument; the command's one line says it.
    """
    sys.stderr.flush()
    saved = os.dup(2)
    kept = ['keep']
    with tempfile.TemporaryFile() as sink:
        os.dup2(sink.fileno(), 2)
        try:
            yield kept
        finally:
            os.dup2(saved, 2)
            os.close(saved)
            if kept:
                sink.seek(0)
                sys.stderr.write(sink.read().decode(errors='replace'))


def _parameter_message(error: Exception) -> str:
    """Return a refused parameter value in one line: its name, the value and the reason."""
    text = ' '.join(str(error).split())
    match = re.fullmatch(r'Invalid parameter value \((.*)\) for parameter\. Reason: (.*): (\S+)',
                         text)
    if match is None:
        return text
    value, reason, name = match.groups()
    return f'parameter {name} = {value} refused: {reason}'


def _rcl_message(error: Exception) -> str:
    """Return rcl's error in one line, without the C source locations it appends."""
    text = ' '.join(str(error).split())
    return re.sub(r',? at /\S+:\d+', '', text)


def run(args: argparse.Namespace) -> int:
    """Run both nodes until SIGINT or SIGTERM."""
    return _run(option_overrides(args), ros_arguments(args))


def _note(line: str) -> None:
    sys.stderr.write(f'adaptive-gripper bringup: {line}\n')


def _run(overrides: list, arguments: list[str]) -> int:
    if os.environ.get(PARENT_VARIABLE, '').isdigit():
        # Started by a command that stops it (experiment): stop when that one dies, too.
        die_with_parent(signal.SIGTERM, int(os.environ[PARENT_VARIABLE]))
    context = Context()
    with _stderr_kept() as kept:
        try:
            rclpy.init(args=['adaptive-gripper', *arguments], context=context,
                       signal_handler_options=SignalHandlerOptions.NO)
        except RuntimeError as error:
            # rcl refuses its arguments (a bad remap rule or parameter file)
            kept.clear()
            raise CliError(_rcl_message(error)) from None
    node = claim = None
    # The driver's control loop runs in its own thread; the executor only serves requests (the
    # action's execute callback and locate wait on their grasp, hence several threads).
    executor = MultiThreadedExecutor(num_threads=4, context=context)
    try:
        with StopSignals() as signals:
            # Bad values first: they are refused at once, not after the discovery wait.
            wait = check_parameters(context, overrides)
            claim, reason = claim_driver(context, NAMESPACE, wait, note=_note,
                                         cancel=signals.event)
            if reason is not None:
                raise CliError(reason)
            if signals.event.is_set():
                return 0
            node = GripperDriver(context=context, parameter_overrides=overrides)
            executor.add_node(node)
            executor.add_node(node.estimator)
            node.get_logger().info(f'{READY_LINE}: gripper_driver and locating_estimator')
            try:
                spin_until_stopped(executor, signals.event, context)
            finally:
                stopping, node = node, None
                stop_nodes(executor, [stopping], context)
    except (ParameterException, ValueError) as error:
        # a bad value in a parameter file or on the command line: one line, exit status 2
        raise CliError(_parameter_message(error)) from None
    except HardwareError as error:
        # the backend's device cannot be reached (a serial port missing, no reply)
        raise CliError(f'backend: {error}') from None
    finally:
        if node is not None:
            node.destroy_node()
        executor.shutdown(timeout_sec=0.0)
        rclpy.try_shutdown(context=context)
        if claim is not None:
            claim.release()
    return 0
