"""The Jazzy ``main()`` idiom of the node executables, and the DDS transport they prefer."""

import os
from typing import Callable

import rclpy
from rclpy.executors import Executor, ExternalShutdownException
from rclpy.node import Node


def spin_node(factory: Callable[[], Node], executor: Callable[[], Executor],
              args: 'list[str] | None' = None) -> None:
    """
    Init rclpy, spin the node that ``factory`` makes until Ctrl-C or shutdown, clean up.

    :param factory: makes the node (after rclpy.init)
    :param executor: makes the executor to spin it on
    :param args: command line arguments (None: sys.argv)
    """
    prefer_udp_transport()
    rclpy.init(args=args)
    node = None
    try:
        node = factory()
        runner = executor()
        runner.add_node(node)
        # The driver brings its locating_estimator node: spin it with the driver.
        companion = getattr(node, 'estimator', None)
        if companion is not None:
            runner.add_node(companion)
        runner.spin()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()


def prefer_udp_transport() -> None:
    """
    Use Fast DDS over UDP loopback unless the user chose its transports.

    A process killed without cleanup leaves Fast DDS shared-memory ports behind in /dev/shm, and
    later participants on the machine may then stall on them (eProsima/Fast-DDS#1144). UDP
    loopback does not depend on that state.
    Setting ``FASTDDS_BUILTIN_TRANSPORTS`` (e.g. to ``DEFAULT``) overrides this. Call it before
    ``rclpy.init``: Fast DDS reads the variable when a participant is created.
    """
    os.environ.setdefault('FASTDDS_BUILTIN_TRANSPORTS', 'UDPv4')
