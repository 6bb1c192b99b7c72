"""The command-line clients against a bring-up in a child process: grasp, monitor, experiment."""

import contextlib
import json
import os
import select
import signal
import subprocess
import sys

from adaptive_gripper.cli.bringup_process import BringupProcess
from adaptive_gripper.cli.experiment import PARTS
import pytest

CLI = [sys.executable, '-m', 'adaptive_gripper.cli.main']


@pytest.fixture(scope='module')
def bringup(module_ros_domain_id):
    """Yield the module's bring-up (simulation as fast as possible); each command spawns."""
    process = BringupProcess(real_time_factor=0.0, discovery_wait=0.0).start()
    yield process
    assert process.stop() == 0, process.log()


def cli(*args, timeout=120.0):
    return subprocess.run([*CLI, *args], capture_output=True, text=True, timeout=timeout,
                          env=dict(os.environ))


def test_grasp_command_succeeds_with_progress(bringup):
    done = cli('grasp', '--part', 'T1', '--offset', '0.03', '--timeout', '10', '--wait', '30')
    assert done.returncode == 0, done.stdout + done.stderr
    lines = done.stdout.strip().splitlines()
    # without a terminal: one progress line per stage change, then the result
    assert lines[0].split()[0] in ('APPROACH', 'ADAPTING', 'LOCATING')
    assert 'rank' in lines[0] and 'current' in lines[0]
    assert any(line.startswith('LOCATING') for line in lines)
    assert lines[-1].startswith('located T1 (basic): location time')


def test_grasp_command_refusals(bringup):
    bad = cli('grasp', '--part', 'C', '--offset', '-1')
    assert bad.returncode == 2 and bad.stderr.count('\n') == 1 and '--offset' in bad.stderr
    refused = cli('grasp', '--part', 'C', '--max-current', '500', '--wait', '30')
    assert refused.returncode == 1
    assert 'ERROR_INVALID_GOAL' in refused.stdout and 'max_current' in refused.stdout


def test_grasp_command_without_driver(ros_domain_id):
    done = cli('grasp', '--part', 'C', '--wait', '1')
    assert done.returncode == 2 and 'no gripper_driver' in done.stderr
    assert 'Traceback' not in done.stderr


@contextlib.contextmanager
def running(*args: str, **popen):
    """Run the command line in a child process; kill it if the test leaves it running."""
    popen.setdefault('stdout', subprocess.PIPE)
    process = subprocess.Popen([*CLI, *args], text=True, **popen)
    try:
        yield process
    finally:
        if process.poll() is None:
            process.kill()
            process.wait()


def first_line(process: subprocess.Popen, timeout: float) -> str:
    """Return the first line ``process`` prints, waiting at most ``timeout`` s ('' if none)."""
    if not select.select([process.stdout], [], [], timeout)[0]:
        return ''
    return process.stdout.readline()


def test_grasp_command_ctrl_c_cancels(ros_domain_id):
    # A bring-up of its own, paced at real time: the grasp takes its 1.6 s of simulated time at
    # least in wall time (a busy machine only makes that longer), so Ctrl-C comes while it runs.
    with BringupProcess(real_time_factor=1.0, discovery_wait=0.0) as bringup, \
            running('grasp', '--part', 'P', '--offset', '0.04', '--timeout', '60', '--wait',
                    '30') as process:
        first = first_line(process, 60.0)
        assert 'rank' in first, (first, bringup.log())
        process.send_signal(signal.SIGINT)
        out, _ = process.communicate(timeout=30)
    assert process.returncode == 130
    assert 'canceled' in out


def test_monitor_prints_stage_changes(bringup):
    # the first line is the state the monitor finds; --changes counts the changes after it
    with running('monitor', '--changes', '3', '--duration', '60') as monitor:
        assert monitor.stdout.readline().startswith('watching /gripper/locating_state')
        # the idle driver publishes its state at idle_rate: the monitor's first line shows that
        # it receives before the grasp starts (bounded: the monitor ends after --duration)
        first = monitor.stdout.readline()
        assert 'rank' in first, first
        grasped = cli('grasp', '--part', 'T2', '--offset', '0.03', '--timeout', '10')
        assert grasped.returncode == 0, grasped.stdout + grasped.stderr
        out, _ = monitor.communicate(timeout=90)
    assert monitor.returncode == 0
    lines = [first.strip()] + out.strip().splitlines()
    assert len(lines) == 4, lines
    names = [line.split()[2] for line in lines]
    assert 'APPROACH' in names and all('rank' in line and 'free motions' in line
                                       for line in lines)
    # times count from the grasp's start: 0 at APPROACH, then the grasp's own seconds
    times = [float(line.split()[0]) for line in lines]
    assert times[names.index('APPROACH')] == 0.0
    assert all(0.0 <= time < 30.0 for time in times[names.index('APPROACH'):])


def test_experiment_json_through_the_action(bringup, tmp_path):
    done = cli('experiment', '--json', '--attach', '--timeout', '10', '--record', str(tmp_path),
               timeout=240)
    # P is not located at Table I's placement in simulation (docs/sim/adaptive.md, Table I):
    # the experiment says so in its rows and exits 1, the rest of its answer complete.
    assert done.returncode == 1, done.stderr
    data = json.loads(done.stdout)
    rows = data['rows']
    assert [(row['part'], row['scheme']) for row in rows] == [
        (part, scheme) for part in PARTS for scheme in ('basic', 'joint_b_fixed')]
    for row in rows:
        assert set(row) >= {'part', 'scheme', 'success', 'location_time'}
        assert (row['location_time'] is not None and row['location_time'] > 0) == row['success']
    assert [(row['part'], row['scheme']) for row in rows if not row['success']] == [
        ('P', 'basic'), ('P', 'joint_b_fixed')], rows
    assert data['parts_compared'] == ['T1', 'T2', 'C'] and 0 < data['mean_reduction'] < 1
    # one recording per grasp, each with its grasp's locating states
    from mcap.reader import make_reader
    for part in PARTS:
        for scheme in ('basic', 'joint_b_fixed'):
            with open(tmp_path / f'{part}_{scheme}.mcap', 'rb') as stream:
                summary = make_reader(stream).get_summary()
            counts = {summary.channels[key].topic: count
                      for key, count in summary.statistics.channel_message_counts.items()}
            assert counts.get('/gripper/locating_state', 0) > 50, (part, scheme, counts)
            # the description in every file, though published once when the recording began
            assert counts.get('/gripper/robot_description') == 1, (part, scheme, counts)
            # log times on the /clock base of the driver at factor 0: simulation seconds
            assert summary.statistics.message_end_time < 10**6 * 10**9
    assert '[8/8]' in done.stderr


def test_bringup_refuses_a_bad_parameter_in_one_line(ros_domain_id):
    done = cli('bringup', '--ros-args', '-p', 'goal_policy:=maybe', timeout=60)
    assert done.returncode == 2
    error = [line for line in done.stderr.splitlines() if 'error' in line]
    assert len(error) == 1 and 'goal_policy' in error[0] and 'Traceback' not in done.stderr


def test_bringup_refuses_a_negative_discovery_wait_in_one_line(ros_domain_id):
    done = cli('bringup', '--discovery-wait', '-1', timeout=60)
    assert done.returncode == 2, done.stderr
    lines = [line for line in done.stderr.splitlines() if line.strip()]
    assert len(lines) == 1 and 'discovery_wait' in lines[0], done.stderr


@pytest.mark.parametrize(('arguments', 'named'), [
    (['--params-file', '/nonexistent/params.yaml'], 'params file'),
    (['--params-file', 'MALFORMED'], 'params file'),
    (['-p', 'gripper_driver:goal_policy:=foo'], 'goal_policy'),
    (['-p', '/gripper/gripper_driver:goal_policy:=foo'], 'goal_policy'),
    (['-p', 'nobody:goal_policy:=preempt'], 'a rule for one node'),
    (['-p', 'no_such:=1'], "no node of the bring-up has a parameter 'no_such'"),
    (['-p', 'gripper_driver:no_such_parameter:=1'], 'no_such_parameter'),
    (['-p', 'default_current:=20.0'], 'default_current 20 A exceeds max_current 10 A'),
    (['-p', 'sim.default_offset:=0.5'], 'beyond the reach of the jaws'),
    (['-p', 'sim.default_yaw:=1.0'], 'sim.default_yaw'),
    (['-r', '__ns:=/bad-ns'], 'remap rule'),
])
def test_bringup_bad_ros_arguments_are_one_line_exit_2(ros_domain_id, tmp_path, arguments,
                                                       named):
    if 'MALFORMED' in arguments:
        bad = tmp_path / 'bad.yaml'
        bad.write_text('gripper_driver:\n  ros__parameters: [1, 2\n')
        arguments = [str(bad) if item == 'MALFORMED' else item for item in arguments]
    # (no DDS look for another driver: some values are only refused once the nodes are made)
    done = cli('bringup', '--discovery-wait', '0', '--ros-args', *arguments, timeout=60)
    assert done.returncode == 2, done.stderr
    lines = [line for line in done.stderr.splitlines() if line.strip()]
    assert len(lines) == 1 and named in lines[0], done.stderr
    assert '/project/src' not in lines[0]


def test_grasp_command_plots_its_timeline(bringup, tmp_path):
    picture = tmp_path / 'timeline.png'
    done = cli('grasp', '--part', 'T2', '--offset', '0.03', '--timeout', '10', '--wait', '30',
               '--plot', str(picture))
    assert done.returncode == 0, done.stdout + done.stderr
    assert f'timeline written to {picture}' in done.stdout
    assert picture.read_bytes()[:8] == b'\x89PNG\r\n\x1a\n' and picture.stat().st_size > 20000
