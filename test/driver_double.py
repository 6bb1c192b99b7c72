"""
A stand-in for the gripper driver that accepts a grasp and never ends it (run as a process).

It offers the public names the clients wait for (``grasp``, ``locate``, ``stop``, ``release``,
``reset`` under /gripper, node ``gripper_driver``), prints ``ready`` once up and ``accepted`` when
a goal is accepted, and then only waits: the tests kill it with SIGKILL in the middle of the grasp.
"""

import threading

from adaptive_gripper_interfaces.action import Grasp
from adaptive_gripper_interfaces.srv import Locate
import rclpy
from rclpy.action import ActionServer, GoalResponse
from rclpy.callback_groups import ReentrantCallbackGroup
from rclpy.executors import MultiThreadedExecutor
from std_srvs.srv import Trigger


def main() -> None:
    """Serve until killed."""
    rclpy.init()
    node = rclpy.create_node('gripper_driver', namespace='/gripper')
    never = threading.Event()

    def execute(_handle) -> Grasp.Result:
        # Runs once the acceptance has been sent.
        print('accepted', flush=True)
        never.wait()
        return Grasp.Result()

    ActionServer(node, Grasp, 'grasp', execute, goal_callback=lambda _goal: GoalResponse.ACCEPT,
                 callback_group=ReentrantCallbackGroup())
    node.create_service(Locate, 'locate', lambda _request, response: response)
    for name in ('stop', 'release', 'reset'):
        node.create_service(Trigger, name, lambda _request, response: response)
    executor = MultiThreadedExecutor()
    executor.add_node(node)
    print('ready', flush=True)
    executor.spin()


if __name__ == '__main__':
    main()
