"""
An rclpy ActionClient that cannot lose a reply (guards the rclpy 7.1 action-client race).

rclpy 7.1 (Jazzy) sends a goal, cancel or result request and only afterwards stores the reply's
future under the request's sequence number. When another thread spins the executor, the reply can
be taken in between; it is then dropped as "unexpected" and the future never completes
(ros2/rclpy#1123, fixed upstream by ros2/rclpy#1308 with a lock). This subclass applies the same
fix: sending plus registering, and taking replies, happen under one lock, so a reply is taken
either before the request exists (impossible) or after its future is registered.
"""

import threading
from typing import Any

from rclpy.action import ActionClient
from rclpy.task import Future


class SafeActionClient(ActionClient):
    """ActionClient whose request/reply bookkeeping is atomic with respect to the executor."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        """Create the client; arguments as :class:`rclpy.action.ActionClient`."""
        # Created before the base class registers the waitable with the node's executor.
        self._reply_lock = threading.RLock()
        super().__init__(*args, **kwargs)

    def take_data(self) -> dict:
        """Take ready replies from the middleware, never between a send and its registration."""
        with self._reply_lock:
            return super().take_data()

    def send_goal_async(self, goal: Any, feedback_callback: Any = None,
                        goal_uuid: Any = None) -> Future:
        """Send a goal; the reply's future is registered before any reply can be taken."""
        with self._reply_lock:
            return super().send_goal_async(goal, feedback_callback, goal_uuid)

    def _cancel_goal_async(self, goal_handle: Any) -> Future:
        with self._reply_lock:
            return super()._cancel_goal_async(goal_handle)

    def _get_result_async(self, goal_handle: Any) -> Future:
        with self._reply_lock:
            return super()._get_result_async(goal_handle)
