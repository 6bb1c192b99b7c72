"""Recording a grasp to MCAP: every topic with its schema, the counts match the grasp's samples."""

import io
from pathlib import Path
import signal
import time

from adaptive_gripper.cli.bringup_process import BringupProcess
from adaptive_gripper.cli.record import drain
from adaptive_gripper.experiments.run import driver_settings
from adaptive_gripper.ros.client import client_session, make_goal, preset_part
from adaptive_gripper.ros.presence import DISCOVERY_WAIT
from adaptive_gripper.ros.recording import (full_topic, McapRecorder, schema_text,
                                            subscribe_all, TOPICS)
from adaptive_gripper_interfaces.msg import LocatingState
from diagnostic_msgs.msg import DiagnosticArray
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory
import pytest
from test_ros_cli import running
import yaml

TOP = Path(__file__).resolve().parents[1]


def test_schema_text_holds_every_type_it_uses_once():
    text = schema_text('adaptive_gripper_interfaces/msg/LocatingState')
    # The ros2msg layout: the type's own definition, then each type it uses after a separator.
    own = text.split('\n' + '=' * 80 + '\n')[0]
    source = TOP / 'adaptive_gripper_interfaces' / 'msg' / 'LocatingState.msg'
    assert own.strip() == source.read_text().strip()
    for used in ('std_msgs/Header', 'builtin_interfaces/Time', 'geometry_msgs/Twist',
                 'geometry_msgs/Vector3'):
        assert text.count(f'MSG: {used}\n') == 1, used


@pytest.fixture
def bringup(ros_domain_id):
    process = BringupProcess(real_time_factor=0.0, discovery_wait=0.0).start()
    yield process
    assert process.stop() == 0, process.log()


def test_a_recorded_grasp_has_every_topic_and_every_sample(bringup, tmp_path):
    path = tmp_path / 'grasp.mcap'
    with client_session('record_test') as client, \
            running('record', str(path), '--duration', '60') as recorder:
        assert client.wait_for_driver(30.0), bringup.log()
        first = recorder.stdout.readline()
        assert first.startswith('recording'), first
        # the recorder subscribes to every topic before the grasp starts
        names = [full_topic('/gripper', topic) for topic in TOPICS]
        assert client.spin_until(lambda: all(client.node.count_subscribers(name) >= 1
                                             for name in names), 20.0)
        # ... and the driver must have discovered the recorder too, which no process but those
        # two can see: a participant may first learn of another from its periodic announcement,
        # every 3 s with Fast DDS (the bound the bring-up's own discovery wait takes)
        client.spin_until(lambda: False, DISCOVERY_WAIT)
        diagnostics, states = [], []
        client.node.create_subscription(DiagnosticArray, '/diagnostics', diagnostics.append, 10)
        client.node.create_subscription(LocatingState, '/gripper/locating_state',
                                        states.append, 1000)
        assert client.spawn(preset_part('T1'), 0.03).success
        result = client.grasp(make_goal(preset_part('T1'), timeout=10.0), timeout=60.0)
        assert result.success
        # the recorder gets what this client gets: a held state after the result and the
        # diagnostics (published once a second). Stopped when the second diagnostics since the
        # result comes, it has had the first for a second, and takes what had arrived.
        end = result.final_state.header.stamp
        seen = len(diagnostics)
        assert client.spin_until(lambda: len(diagnostics) > seen + 1 and any(
            (state.header.stamp.sec, state.header.stamp.nanosec) > (end.sec, end.nanosec)
            for state in states), 10.0)
        recorder.send_signal(signal.SIGINT)
        out, _ = recorder.communicate(timeout=20)
    # stopped by Ctrl-C: the contract's 130, after the file is written and closed
    assert recorder.returncode == 130 and 'wrote' in out, out
    assert 'simulation time of /clock' in out or 'simulation time of /clock' in first
    counts: dict = {}
    schemas: dict = {}
    metadata: dict = {}
    stages = []
    gaps = []
    end = result.final_state.header.stamp
    with open(path, 'rb') as stream:
        reader = make_reader(stream, decoder_factories=[DecoderFactory()])
        for schema, channel, message, decoded in reader.iter_decoded_messages():
            counts[channel.topic] = counts.get(channel.topic, 0) + 1
            schemas[channel.topic] = schema.name
            metadata[channel.topic] = channel.metadata
            if channel.topic == '/gripper/locating_state':
                stamp = decoded.header.stamp
                # at factor 0 the log time is on /clock's base: the stamps' simulation time
                gaps.append(abs(message.log_time - (stamp.sec * 10**9 + stamp.nanosec)))
                if decoded.stage != 0 and (stamp.sec, stamp.nanosec) <= (end.sec, end.nanosec):
                    stages.append(decoded.stage)
    # on the stamps' base: a log time is the receive time on /clock, apart from the stamp by
    # the recorder's delay, which at factor 0 is simulation time running many times faster than
    # the wall clock (0.5 s of it seen on a loaded machine); a log time on the wall clock's base
    # would be off by decades
    assert max(gaps) < 10e9, max(gaps)
    for topic, type_name in TOPICS.items():
        name = topic if topic.startswith('/') else f'/gripper/{topic}'
        assert counts.get(name, 0) > 0, (name, counts)
        assert schemas[name] == type_name.replace('/msg/', '/')
    assert counts['/gripper/robot_description'] == 1
    # rosbag2's channel metadata: the publishers' offered QoS and the type hash
    described = yaml.safe_load(metadata['/gripper/robot_description']['offered_qos_profiles'])
    assert [profile['durability'] for profile in described] == ['transient_local']
    states = yaml.safe_load(metadata['/gripper/locating_state']['offered_qos_profiles'])
    assert [(profile['reliability'], profile['durability']) for profile in states] == [
        ('reliable', 'volatile')]
    assert set(states[0]) == {'history', 'depth', 'reliability', 'durability', 'deadline',
                              'lifespan', 'liveliness', 'liveliness_lease_duration',
                              'avoid_ros_namespace_conventions'}
    assert metadata['/gripper/locating_state']['topic_type_hash'].startswith('RIHS01_')
    # every control sample of the grasp: as many locating states as ticks
    assert len(stages) == round(result.total_time / driver_settings().period)


def test_stopping_writes_the_messages_that_had_arrived(ros_domain_id):
    with client_session('drain_recorder') as recording, \
            client_session('drain_probe') as probe:
        recorder = McapRecorder(io.BytesIO())
        subscribe_all(recording.node, recorder.write, '/gripper')
        topic = '/gripper/locating_state'
        received: list = []
        probe.node.create_subscription(LocatingState, topic, received.append, 100)
        publisher = probe.node.create_publisher(LocatingState, topic, 100)
        assert probe.spin_until(lambda: publisher.get_subscription_count() >= 2, 20.0)
        for stage in range(20):
            publisher.publish(LocatingState(stage=stage % 8))
        # the same samples reach the probe: they wait in the recorder's queue, not yet taken
        assert probe.spin_until(lambda: len(received) == 20, 10.0)
        assert recorder.counts[topic] == 0
        deadline = time.monotonic() + 10.0
        while recorder.counts[topic] < 20 and time.monotonic() < deadline:
            drain(recording, recorder)
        assert recorder.counts[topic] == 20


def test_the_recorder_follows_the_simulation_s_clock_at_real_time_factor_one(ros_domain_id):
    # At factor 1 the simulation's stamps are still simulation time on /clock (the driver's one
    # clock): a recorder's log times must follow it there too.
    from adaptive_gripper.ros.recording import follow_driver_clock
    with BringupProcess(real_time_factor=1.0, discovery_wait=0.0) as bringup, \
            client_session('clock_follower') as client:
        assert client.wait_for_driver(30.0), bringup.log()
        assert follow_driver_clock(client, 20.0)
        assert client.node.get_parameter('use_sim_time').value
        # the simulation's time (it starts at 0 and stands still while idle), not the wall's
        assert client.node.get_clock().now().nanoseconds < time.time() * 1e9 / 2
