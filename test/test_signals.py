"""
SIGTERM and SIGINT stop every long-running command cleanly, across processes.

Each signal is sent from the test with ``subprocess.Popen.send_signal`` (a background job of a
shell script would ignore SIGINT). The bring-up (SIGTERM with a goal, SIGINT with a ``locate``
call in flight) and the ``gripper_driver`` executable answer the active goal (aborted,
ERROR_STOPPED) and exit within the 3 s the docs promise; a second bring-up on the same domain and
namespace refuses to start; ``grasp`` cancels its goal on any way out before the result;
``record`` closes a file every MCAP reader opens; ``monitor`` exits 130 or 143; ``experiment``,
``sweep`` and ``emulate`` take their children and files down with them.
"""

import os
from pathlib import Path
import signal
import subprocess
import sys
import time

from adaptive_gripper.cli.bringup_process import BringupProcess
from adaptive_gripper.ros.client import client_session, make_goal, preset_part
from adaptive_gripper.ros.presence import DISCOVERY_WAIT
from adaptive_gripper.ros.recording import full_topic, TOPICS
from adaptive_gripper_interfaces.action import Grasp
from adaptive_gripper_interfaces.msg import LocatingState
from adaptive_gripper_interfaces.srv import Locate
import pytest
from test_ros_cli import running

CLI = [sys.executable, '-m', 'adaptive_gripper.cli.main']
ROOT = Path(__file__).resolve().parents[1]
RESULT = Grasp.Result
# The docs' promise: a stop signal ends a bring-up within this long (wall time is the point).
STOP_WITHIN = 3.0
ABORTED = 6  # GoalStatus.STATUS_ABORTED


def wait_exit(process: subprocess.Popen, limit: float) -> float:
    """Wait for ``process`` to exit (at most ``limit`` s); return how long it took."""
    start = time.monotonic()
    process.wait(limit)
    return time.monotonic() - start


def children(pid: int) -> 'list[int]':
    """Return the pids of the direct children of ``pid`` (Linux /proc)."""
    found = []
    for task in Path(f'/proc/{pid}/task').iterdir():
        try:
            found += [int(child) for child in (task / 'children').read_text().split()]
        except FileNotFoundError:
            pass  # the thread ended between the listing and the read
    return found


def alive(pid: int) -> bool:
    """Return whether ``pid`` runs (a zombie counts as gone)."""
    try:
        state = Path(f'/proc/{pid}/stat').read_text().rsplit(')', 1)[1].split()[0]
    except FileNotFoundError:
        return False
    return state != 'Z'


def wait_until(condition, limit: float) -> bool:
    deadline = time.monotonic() + limit
    while not condition():
        if time.monotonic() > deadline:
            return False
        time.sleep(0.05)
    return True


# --- the bring-up and the driver executable -----------------------------------------------------

def _locate_in_flight(client):
    """Start a locate call of a long grasp of P; return its future once the grasp runs."""
    stages: list = []
    topic = f'{client.namespace}/locating_state'
    client.node.create_subscription(LocatingState, topic,
                                    lambda state: stages.append(state.stage), 100)
    assert client.spin_until(lambda: client.node.count_publishers(topic) >= 1, 20.0)
    goal = make_goal(preset_part('P'), timeout=60.0)
    request = Locate.Request(part=goal.part, scheme=goal.scheme, timeout=goal.timeout)
    future = client.locate_client.call_async(request)
    grasping = (LocatingState.STAGE_APPROACH, LocatingState.STAGE_ADAPTING,
                LocatingState.STAGE_LOCATING)
    assert client.spin_until(lambda: any(stage in grasping for stage in stages), 20.0), stages
    return future


def _action_in_flight(client):
    """Start a long grasp of P through the action; return its result future once it runs."""
    seen: list = []
    handle = client.send_grasp(make_goal(preset_part('P'), timeout=60.0), seen.append)
    assert client.spin_until(lambda: len(seen) > 3, 20.0)
    return handle.get_result_async()


def assert_stops_mid_grasp(client, process, signum, request_kind):
    """Signal ``process`` mid-grasp: the goal is aborted (ERROR_STOPPED), the process exits."""
    assert client.spawn(preset_part('P'), 0.04).success
    future = (_action_in_flight if request_kind == 'action' else _locate_in_flight)(client)
    process.send_signal(signum)
    sent = time.monotonic()
    assert client.spin_until(future.done, STOP_WITHIN)
    answer = future.result()
    result = answer.result if request_kind == 'action' else answer
    assert result.error_code == RESULT.ERROR_STOPPED and not result.success
    assert result.message == 'stopped: the driver is shutting down'
    if request_kind == 'action':
        assert answer.status == ABORTED
    process.wait(STOP_WITHIN)
    assert time.monotonic() - sent < STOP_WITHIN


def test_the_driver_executable_stops_on_sigterm_with_a_goal_in_flight(ros_domain_id):
    executable = Path(sys.executable).with_name('gripper_driver')
    process = subprocess.Popen([str(executable), '--ros-args', '-p', 'sim.real_time_factor:=1.0'],
                               stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        with client_session('executable_client') as client:
            assert client.wait_for_driver(30.0)
            assert_stops_mid_grasp(client, process, signal.SIGTERM, 'action')
    finally:
        if process.poll() is None:
            process.kill()
        output = process.communicate()[0]
    assert process.returncode == 0, output
    assert 'Traceback' not in output


# --- one driver per gripper, and the bring-up's stop ---------------------------------------------

def test_a_second_bringup_refuses_to_start_and_the_first_stops_on_sigterm(ros_domain_id):
    # (the DDS look of a default start is exercised by test_two_hosts' bring-up)
    first = BringupProcess(real_time_factor=1.0, discovery_wait=0.0).start()
    try:
        with client_session('duplicate_client') as client:
            # experiment first, the moment the driver is up: it looks as long as a bring-up does
            assert wait_until(lambda: first.ready() or not first.alive(), 60.0), first.log()
            for command in ([*CLI, 'experiment', '--json'], [*CLI, 'bringup'],
                            [str(Path(sys.executable).with_name('gripper_driver'))]):
                second = subprocess.run(command, capture_output=True, text=True, timeout=60)
                assert second.returncode == 2, (command, second.stdout, second.stderr)
                lines = [line for line in second.stderr.splitlines() if 'error' in line]
                assert len(lines) == 1, second.stderr
                assert 'already runs under /gripper' in lines[0], second.stderr
                assert f'ROS_DOMAIN_ID {ros_domain_id}' in lines[0]
            assert client.wait_for_driver(30.0), first.log()
            # another namespace is another gripper: it starts beside the first (and stops on
            # SIGINT with a locate call in flight)
            with BringupProcess(real_time_factor=1.0, ros_args=['-r', '__ns:=/left'],
                                discovery_wait=0.0) as left, \
                    client_session('left_client', '/left') as other:
                assert other.wait_for_driver(30.0), left.log()
                assert_stops_mid_grasp(other, left.process, signal.SIGINT, 'locate')
            assert left.stop() == 0 and 'Traceback' not in left.log()
            # the first was not disturbed: one driver answers, once per sample
            assert client.spawn(preset_part('T1'), 0.03).success
            feedback: list = []
            result = client.grasp(make_goal(preset_part('T1'), timeout=10.0), feedback.append,
                                  timeout=60.0)
            assert result.success, result.message
            stamps = [(item.state.header.stamp.sec, item.state.header.stamp.nanosec)
                      for item in feedback]
            assert len(stamps) == len(set(stamps)), 'feedback from two drivers'
            assert client.trigger('release', 30.0).success
            # SIGTERM mid-grasp: the goal is answered and the bring-up gone within 3 s
            assert_stops_mid_grasp(client, first.process, signal.SIGTERM, 'action')
    finally:
        code = first.stop()
    assert code == 0, first.log()
    assert 'Traceback' not in first.log()


# --- the clients --------------------------------------------------------------------------------

@pytest.fixture(scope='module')
def bringup(module_ros_domain_id):
    """Yield a client of the module's bring-up in real time (a grasp lasts long enough to stop)."""
    process = BringupProcess(real_time_factor=1.0, discovery_wait=0.0).start()
    with client_session('signal_module_client') as client:
        assert client.wait_for_driver(30.0), process.log()
        client.bringup = process
        yield client
    assert process.stop() == 0, process.log()


def assert_idle_and_working(client):
    """Check that the driver runs no goal any more: the next is not BUSY, and it is located."""
    assert client.spawn(preset_part('T1'), 0.03).success
    result = client.grasp(make_goal(preset_part('T1'), timeout=10.0), timeout=60.0)
    assert result.error_code != RESULT.ERROR_BUSY and result.success, result.message
    assert client.trigger('release', 30.0).success


@pytest.mark.parametrize('signum, status', [(signal.SIGTERM, 143), (signal.SIGINT, 130)])
def test_grasp_cancels_its_goal_on_a_stop_signal(bringup, signum, status):
    with running('grasp', '--part', 'P', '--offset', '0.04', '--timeout', '60',
                 '--wait', '30') as process:
        first = process.stdout.readline()
        assert 'rank' in first, first
        process.send_signal(signum)
        out, _ = process.communicate(timeout=30)
    assert process.returncode == status, out
    assert 'canceled: canceled by the client' in out
    assert_idle_and_working(bringup)


def test_grasp_cancels_its_goal_when_it_stops_waiting_for_the_result(bringup):
    with running('grasp', '--part', 'P', '--offset', '0.04', '--timeout', '60', '--wait', '30',
                 '--result-wait', '0.3') as process:
        out, _ = process.communicate(timeout=60)
    assert process.returncode == 1, out
    assert 'no result within --result-wait 0.3 s: the goal is canceled' in out
    assert_idle_and_working(bringup)


def test_record_closes_a_readable_file_on_sigterm(bringup, tmp_path):
    from mcap.reader import make_reader
    path = tmp_path / 'stopped.mcap'
    with running('record', str(path)) as process:
        assert process.stdout.readline().startswith('recording')
        names = [full_topic('/gripper', topic) for topic in TOPICS]
        assert bringup.spin_until(lambda: all(bringup.node.count_subscribers(name) >= 1
                                              for name in names), 20.0)
        # the driver's side of that discovery cannot be seen from here (test_recording.py)
        bringup.spin_until(lambda: False, DISCOVERY_WAIT)
        assert_idle_and_working(bringup)
        process.send_signal(signal.SIGTERM)
        out, _ = process.communicate(timeout=30)
    assert process.returncode == 143, out
    written = int(out.split('wrote ')[1].split()[0])
    # the reader that needs the summary and the footer reads every message written
    with open(path, 'rb') as stream:
        reader = make_reader(stream)
        summary = reader.get_summary()
        messages = [channel.topic for _, channel, _ in reader.iter_messages()]
    assert summary is not None and summary.statistics.message_count == len(messages) == written
    assert '/gripper/locating_state' in messages


@pytest.mark.parametrize('signum, status', [(signal.SIGINT, 130), (signal.SIGTERM, 143)])
def test_monitor_exits_with_the_status_of_its_signal(bringup, signum, status):
    with running('monitor') as process:
        assert process.stdout.readline().startswith('watching')
        assert 'rank' in process.stdout.readline()
        process.send_signal(signum)
        process.communicate(timeout=30)
    assert process.returncode == status


# --- commands with children ---------------------------------------------------------------------

@pytest.mark.parametrize('signum', [signal.SIGTERM, signal.SIGKILL])
def test_experiment_takes_its_bringup_down(ros_domain_id, signum):
    with running('experiment', '--json', '--discovery-wait', '0',
                 stderr=subprocess.PIPE) as process:
        assert 'starting the simulated bring-up' in process.stderr.readline()
        assert wait_until(lambda: children(process.pid), 30.0)
        (child,) = children(process.pid)
        process.send_signal(signum)
        process.communicate(timeout=30)
        # SIGTERM: the experiment stops its bring-up; SIGKILL: the kernel tells the bring-up
        assert wait_until(lambda: not alive(child), 10.0), f'bring-up {child} still runs'
    assert process.returncode == (143 if signum == signal.SIGTERM else -signal.SIGKILL)


@pytest.mark.slow
@pytest.mark.parametrize('signum', [signal.SIGTERM, signal.SIGKILL])
def test_sweep_takes_its_workers_down(tmp_path, signum):
    out = tmp_path / 'sweep.csv'
    spec = ROOT / 'config' / 'sweeps' / 'rigid_area_small.yaml'
    with running('sweep', str(spec), '--out', str(out), '--workers', '2',
                 stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL) as process:
        assert wait_until(lambda: len(children(process.pid)) >= 2, 60.0)
        workers = children(process.pid)
        process.send_signal(signum)
        process.wait(30)
        assert wait_until(lambda: not any(alive(pid) for pid in workers), 10.0), workers
    assert process.returncode == (143 if signum == signal.SIGTERM else -signal.SIGKILL)
    # what was done stays: the CSV has its header and can be resumed
    assert out.read_text().startswith('key,index,')


@pytest.mark.slow
def test_emulate_removes_its_port_on_sigterm(tmp_path):
    port = tmp_path / 'roboclaw'
    with running('emulate', 'roboclaw', '--port', str(port), stdin=subprocess.PIPE) as process:
        assert wait_until(port.exists, 60.0)
        target = os.readlink(port)
        process.send_signal(signal.SIGTERM)
        out, _ = process.communicate(timeout=30)
    assert process.returncode == 0, out
    assert 'served' in out
    assert not os.path.lexists(port) and target.startswith('/dev/pts/')


# --- how a command is told (in this process) ----------------------------------------------------

def test_the_first_stop_signal_raises_and_a_second_is_ignored_while_cleaning_up():
    from adaptive_gripper.signals import raise_on_stop, Terminated
    with raise_on_stop():
        with pytest.raises(Terminated):
            os.kill(os.getpid(), signal.SIGTERM)
            time.sleep(1.0)
        # cleaning up: another signal does not interrupt it
        os.kill(os.getpid(), signal.SIGINT)
        time.sleep(0.05)


def test_a_stop_while_polling_is_raised_by_the_loops_check_not_at_once():
    from adaptive_gripper.signals import check_stop, polling, raise_on_stop
    turns = 0
    with raise_on_stop():
        with pytest.raises(KeyboardInterrupt):
            with polling():
                while turns < 100:
                    if turns == 3:
                        os.kill(os.getpid(), signal.SIGINT)
                    turns += 1
                    time.sleep(0.001)
                    check_stop()
    # raised at the check after the signal, not at an arbitrary point in between
    assert turns == 4
