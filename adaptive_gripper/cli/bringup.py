"""
``adaptive-gripper bringup``: both nodes in one process on the simulation backend.

The nodes read ``config/gripper_driver.yaml`` and ``config/locating_estimator.yaml``; ROS
arguments after ``--ros-args`` come after those files and so override them, e.g.
``adaptive-gripper bringup --ros-args -p sim.real_time_factor:=0.0``. SIGINT and SIGTERM stop
the process cleanly (motor to 0 V, nodes destroyed, context shut down).
"""

import argparse
import signal
import threading
from typing import Any

from adaptive_gripper.cli.common import CliError
from adaptive_gripper.nodes.driver import GripperDriver
from adaptive_gripper.nodes.estimator import LocatingEstimator
from adaptive_gripper.ros.config import node_parameter_args
from adaptive_gripper.ros.spin import prefer_udp_transport
import rclpy
from rclpy.context import Context
from rclpy.exceptions import ParameterException
from rclpy.executors import (Executor, ExternalShutdownException, MultiThreadedExecutor,
                             SingleThreadedExecutor)
from rclpy.parameter import Parameter
from rclpy.signals import SignalHandlerOptions


HELP = 'both ROS nodes in one process on the simulation backend'


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the options of ``bringup``."""
    parser.add_argument('--real-time-factor', type=float, default=None, metavar='RTF',
                        help='simulation speed: 1 real time, 0 as fast as possible '
                             '(default: the config file, 1)')
    parser.add_argument('--design', choices=('adaptive', 'rigid'), default=None,
                        help='mechanism (default: the config file, adaptive)')
    parser.add_argument('--ros-args', dest='ros_args', nargs=argparse.REMAINDER, default=[],
                        help='ROS arguments (remappings, -p name:=value, --params-file FILE)')


def ros_arguments(args: argparse.Namespace) -> list[str]:
    """Return the full ROS argument list: the config files, the options, then the user's."""
    files = node_parameter_args('gripper_driver.yaml', 'locating_estimator.yaml')
    user = [item for item in args.ros_args if item != '--ros-args']
    return ['--ros-args', *files, *user]


def driver_overrides(args: argparse.Namespace) -> 'list[Parameter]':
    """Return the driver parameters set by the options (they win over files and -p)."""
    overrides = []
    if args.real_time_factor is not None:
        if not args.real_time_factor >= 0.0:
            raise ValueError(f'--real-time-factor must be >= 0, got {args.real_time_factor}')
        overrides.append(Parameter('sim.real_time_factor', value=float(args.real_time_factor)))
    if args.design is not None:
        overrides.append(Parameter('design', value=args.design))
    return overrides


def _spin_until(executor: Executor, stop: threading.Event, context: Context) -> None:
    try:
        while not stop.is_set() and context.ok():
            executor.spin_once(timeout_sec=0.1)
    except ExternalShutdownException:
        stop.set()


def run(args: argparse.Namespace) -> int:
    """Run both nodes until SIGINT or SIGTERM."""
    overrides = driver_overrides(args)
    prefer_udp_transport()
    context = Context()
    rclpy.init(args=['adaptive-gripper', *ros_arguments(args)], context=context,
               signal_handler_options=SignalHandlerOptions.NO)
    stop = threading.Event()

    def on_signal(signum: int, frame: Any) -> None:
        stop.set()

    previous = {sig: signal.signal(sig, on_signal) for sig in (signal.SIGINT, signal.SIGTERM)}
    nodes: list = []
    # The driver's action and locate callbacks wait for their grasp: it needs the threads of a
    # MultiThreadedExecutor. The estimator gets its own single-threaded executor and thread, so
    # that each executor scans only its own node's entities per callback (rclpy rebuilds the
    # wait set every time): that halves the cost of each lock-step round trip.
    executor = MultiThreadedExecutor(num_threads=8, context=context)
    estimator_executor = SingleThreadedExecutor(context=context)
    estimator_thread = threading.Thread(target=_spin_until, name='locating_estimator',
                                        args=(estimator_executor, stop, context), daemon=True)
    try:
        nodes.append(GripperDriver(context=context, parameter_overrides=overrides))
        nodes.append(LocatingEstimator(context=context))
        executor.add_node(nodes[0])
        estimator_executor.add_node(nodes[1])
        estimator_thread.start()
        nodes[0].get_logger().info('bring-up ready: gripper_driver and locating_estimator')
        _spin_until(executor, stop, context)
    except ExternalShutdownException:
        pass
    except ParameterException as error:
        # a bad value in a parameter file or on the command line: one line, exit status 2
        raise CliError(' '.join(str(error).split())) from None
    finally:
        stop.set()
        if estimator_thread.is_alive():
            estimator_thread.join(timeout=2.0)
        estimator_executor.shutdown(timeout_sec=2.0)
        executor.shutdown(timeout_sec=2.0)
        for node in reversed(nodes):
            node.destroy_node()
        rclpy.try_shutdown(context=context)
        for sig, handler in previous.items():
            signal.signal(sig, handler)
    return 0
