"""
The bring-up killed with SIGKILL during a grasp: the client notices, a new bring-up works.

The processes run Fast DDS over UDP (``ros/spin.py``), so a killed one leaves no shared-memory
port behind for the next to stall on: the restarted bring-up on the same domain grasps at once.
"""

import signal
import time

from adaptive_gripper.cli.bringup_process import BringupProcess
from adaptive_gripper.ros.client import client_session, DriverGone, make_goal, preset_part
import pytest


def test_a_killed_bringup_is_noticed_and_a_new_one_comes_up_clean(ros_domain_id):
    first = BringupProcess(real_time_factor=1.0, discovery_wait=0.0).start()
    try:
        with client_session('kill_client', alive_timeout=3.0) as client:
            assert client.wait_for_driver(30.0), first.log()
            assert client.spawn(preset_part('P'), 0.04).success
            seen = []
            handle = client.send_grasp(make_goal(preset_part('P'), timeout=30.0),
                                       lambda feedback: seen.append(feedback))
            assert client.spin_until(lambda: len(seen) > 3, 10.0)
            first.process.send_signal(signal.SIGKILL)
            killed = time.monotonic()
            with pytest.raises(DriverGone):
                client.grasp_result(handle, timeout=30.0)
            assert time.monotonic() - killed < 10.0
    finally:
        first.stop()
    second = BringupProcess(real_time_factor=0.0, discovery_wait=0.0).start()
    try:
        with client_session('restart_client') as client:
            assert client.wait_for_driver(30.0), second.log()
            assert client.spawn(preset_part('T1'), 0.03).success
            assert client.grasp(make_goal(preset_part('T1'), timeout=10.0), timeout=60.0).success
    finally:
        assert second.stop() == 0, second.log()
