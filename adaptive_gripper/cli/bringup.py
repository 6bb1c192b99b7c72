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
from adaptive_gripper.hardware.interface import HardwareError
from adaptive_gripper.nodes.driver import GripperDriver
from adaptive_gripper.ros.config import node_parameter_args
from adaptive_gripper.ros.spin import prefer_udp_transport
import rclpy
from rclpy.context import Context
from rclpy.exceptions import ParameterException
from rclpy.executors import Executor, ExternalShutdownException, MultiThreadedExecutor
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
    driver = None
    # The driver's control loop runs in its own thread; the executor only serves requests (the
    # action's execute callback and locate wait on their grasp, hence several threads).
    executor = MultiThreadedExecutor(num_threads=4, context=context)
    try:
        driver = GripperDriver(context=context, parameter_overrides=overrides)
        executor.add_node(driver)
        executor.add_node(driver.estimator)
        driver.get_logger().info('bring-up ready: gripper_driver and locating_estimator')
        _spin_until(executor, stop, context)
    except ExternalShutdownException:
        pass
    except ParameterException as error:
        # a bad value in a parameter file or on the command line: one line, exit status 2
        raise CliError(' '.join(str(error).split())) from None
    except HardwareError as error:
        # the backend's device cannot be reached (a serial port missing, no reply)
        raise CliError(f'backend: {error}') from None
    finally:
        stop.set()
        executor.shutdown(timeout_sec=2.0)
        if driver is not None:
            driver.destroy_node()
        rclpy.try_shutdown(context=context)
        for sig, handler in previous.items():
            signal.signal(sig, handler)
    return 0
