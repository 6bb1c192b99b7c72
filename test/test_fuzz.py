"""Random requests against one bring-up: all answered, the driver alive, grasps still work."""

from adaptive_gripper.cli.bringup_process import BringupProcess
from adaptive_gripper.ros.client import client_session, make_goal, preset_part
from driver_fuzz import fuzz


def test_random_goals_spawns_and_parameters_are_all_answered(ros_domain_id):
    bringup = BringupProcess(real_time_factor=0.0, discovery_wait=0.0).start()
    try:
        with client_session('fuzz_client') as client:
            assert client.wait_for_driver(30.0), bringup.log()
            report = fuzz(client, count=150, seed=7, valid_every=50)
            assert not report.unanswered, report.unanswered[:5]
            assert report.succeeded == report.sent['valid grasp'] == 3
            assert bringup.alive()
            client.trigger('reset')
            assert client.spawn(preset_part('T2'), 0.03).success
            assert client.grasp(make_goal(preset_part('T2'), 'joint_b_fixed'),
                                timeout=60.0).success
    finally:
        code = bringup.stop()
    assert code == 0, bringup.log()
    assert 'Traceback' not in bringup.log(), bringup.log()
