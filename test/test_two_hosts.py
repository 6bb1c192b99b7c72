"""
Two hosts: the gripper's bring-up on one, task code and a Dask sweep across to the other.

Two network namespaces joined by a veth pair stand for two machines on one Ethernet segment:
each has only its own loopback and its end of the link (addresses of the benchmarking range
198.18.0.0/15, which nothing else uses), so whatever crosses goes over the link as it would
between machines. The bring-up runs in the first, task code in the second with ROS's default
discovery (no ROS_AUTOMATIC_DISCOVERY_RANGE: the subnet, by multicast); a Dask scheduler in the
first and its worker in the second run a sweep. Creating namespaces needs root (CAP_NET_ADMIN):
without it the test is skipped, saying so.
"""

import os
from pathlib import Path
import shutil
import subprocess
import sys
import time

import pytest
from test_sweep import stop_processes
import yaml

TOP = Path(__file__).resolve().parents[1]
HOST_A, HOST_B = '198.18.24.1', '198.18.24.2'
DASK = Path(sys.executable).with_name('dask')
CLI = [sys.executable, '-m', 'adaptive_gripper.cli.main']


def ip(*args: str) -> subprocess.CompletedProcess:
    """Run ``ip ARGS``; the result (never raises for a failure)."""
    return subprocess.run(['ip', *args], capture_output=True, text=True, timeout=20)


def cannot_make_namespaces() -> 'str | None':
    """Return why network namespaces cannot be made here, or None when they can."""
    if shutil.which('ip') is None:
        return 'no ip command (iproute2: apt-get install iproute2)'
    name = f'ag-probe-{os.getpid()}'
    made = ip('netns', 'add', name)
    if made.returncode != 0:
        return f'cannot create a network namespace: {made.stderr.strip()} (needs root)'
    ip('netns', 'del', name)
    return None


@pytest.fixture(scope='module')
def hosts():
    """Make the two namespaces and their link; yield their names; remove them after."""
    reason = cannot_make_namespaces()
    if reason is not None:
        pytest.skip(reason)
    tag = os.getpid() % 100000
    a, b = f'ag-a-{tag}', f'ag-b-{tag}'
    link_a, link_b = f'ag{tag}a', f'ag{tag}b'
    steps = [('netns', 'add', a), ('netns', 'add', b),
             ('link', 'add', link_a, 'netns', a, 'type', 'veth', 'peer', 'name', link_b,
              'netns', b)]
    for namespace, link, address in ((a, link_a, HOST_A), (b, link_b, HOST_B)):
        steps += [('-n', namespace, 'link', 'set', 'lo', 'up'),
                  ('-n', namespace, 'addr', 'add', f'{address}/24', 'dev', link),
                  ('-n', namespace, 'link', 'set', link, 'up'),
                  # a machine's default route carries multicast; here the link's own route
                  ('-n', namespace, 'route', 'add', '224.0.0.0/4', 'dev', link)]
    try:
        for step in steps:
            done = ip(*step)
            assert done.returncode == 0, f'ip {" ".join(step)}: {done.stderr}'
        yield a, b
    finally:
        for namespace in (a, b):
            ip('netns', 'del', namespace)


def host_env() -> dict:
    """Return the environment of a process on one of the hosts: ROS's default discovery."""
    env = dict(os.environ)
    for name in ('ROS_AUTOMATIC_DISCOVERY_RANGE', 'ROS_LOCALHOST_ONLY', 'ROS_STATIC_PEERS'):
        env.pop(name, None)
    return env


def on(namespace: str, command: list, **options) -> subprocess.Popen:
    """Start ``command`` in the network namespace."""
    return subprocess.Popen(['ip', 'netns', 'exec', namespace, *command], env=host_env(),
                            cwd=TOP, **options)


def stop(process: subprocess.Popen) -> None:
    """Stop a process started with :func:`on` (SIGTERM, then SIGKILL after 15 s)."""
    stop_processes([process], grace=15.0)


def test_two_hosts_task_code_grasps_through_the_link(hosts, ros_domain_id, tmp_path):
    a, b = hosts
    log = open(tmp_path / 'bringup.log', 'w')
    bringup = on(a, [*CLI, 'bringup', '--real-time-factor', '0'], stdout=log,
                 stderr=subprocess.STDOUT)
    try:
        grasp = on(b, [*CLI, 'grasp', '--part', 'T1', '--offset', '0.03', '--timeout', '10',
                       '--wait', '60'], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                   text=True)
        out, err = grasp.communicate(timeout=180)
    finally:
        stop(bringup)
        log.close()
    assert grasp.returncode == 0, (out, err, (tmp_path / 'bringup.log').read_text())
    assert out.strip().splitlines()[-1].startswith('located T1 (basic)')
    assert bringup.returncode == 0, (tmp_path / 'bringup.log').read_text()


WORKERS = """
import sys, time
from distributed import Client
with Client(sys.argv[1], timeout=30) as client:
    deadline = time.monotonic() + 60
    while not client.scheduler_info()['workers'] and time.monotonic() < deadline:
        time.sleep(0.1)
    print(' '.join(client.scheduler_info()['workers']))
"""


@pytest.mark.skipif(not DASK.exists(), reason='distributed is not installed')
def test_two_hosts_dask_sweep_with_the_worker_on_the_other_host(hosts, tmp_path):
    a, b = hosts
    spec = yaml.safe_load((TOP / 'config' / 'sweeps' / 'rigid_area_small.yaml').read_text())
    spec['parameters']['part.radius'] = [0.009, 0.012]
    spec['parameters']['offset'] = [0.0]
    (tmp_path / 'two.yaml').write_text(yaml.safe_dump(spec))
    address = f'tcp://{HOST_A}:8786'
    processes = [on(a, [str(DASK), 'scheduler', '--host', HOST_A, '--port', '8786',
                        '--no-dashboard'], stdout=subprocess.DEVNULL,
                    stderr=open(tmp_path / 'scheduler.log', 'w'))]
    try:
        time.sleep(0.5)
        processes.append(on(b, [str(DASK), 'worker', address, '--nthreads', '1', '--no-nanny',
                                '--no-dashboard', '--host', HOST_B],
                            stdout=subprocess.DEVNULL,
                            stderr=open(tmp_path / 'worker.log', 'w')))
        workers = on(a, [sys.executable, '-c', WORKERS, address], stdout=subprocess.PIPE,
                     stderr=subprocess.PIPE, text=True)
        listed, err = workers.communicate(timeout=120)
        assert workers.returncode == 0, err
        # the one worker is the other host's
        assert listed.split() and all(item.startswith(f'tcp://{HOST_B}:')
                                      for item in listed.split()), listed
        out = tmp_path / 'two.csv'
        sweep = on(a, [*CLI, 'sweep', str(tmp_path / 'two.yaml'), '--out', str(out),
                       '--scheduler', address], stdout=subprocess.PIPE,
                   stderr=subprocess.PIPE, text=True)
        stdout, stderr = sweep.communicate(timeout=180)
    finally:
        for process in reversed(processes):
            stop(process)
    assert sweep.returncode == 0, (stderr, (tmp_path / 'worker.log').read_text()[-2000:])
    assert 'on Dask at' in stdout
    rows = out.read_text().splitlines()
    assert len(rows) == 1 + 2, rows
