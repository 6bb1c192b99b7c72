"""
One driver per namespace on this host: the lock a running driver holds (ros/presence.py).

The lock is held by another process here, as a driver holds it: it is seen at once, names the
holder's pid, and is gone the moment that process dies, SIGKILL included.
"""

import os
import signal
import subprocess
import sys

from adaptive_gripper.ros.presence import DriverLock
import pytest

HOLD = """
import sys
from pathlib import Path
from adaptive_gripper.ros.presence import DriverLock
lock = DriverLock(int(sys.argv[1]), sys.argv[2], Path(sys.argv[3]))
print('held' if lock.acquire() else 'refused', flush=True)
sys.stdin.readline()
"""


@pytest.fixture
def holder(tmp_path):
    """Start a process that takes the lock of domain 7, /gripper; yield it."""
    process = subprocess.Popen([sys.executable, '-c', HOLD, '7', '/gripper', str(tmp_path)],
                               stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
    try:
        assert process.stdout.readline().strip() == 'held'
        yield process
    finally:
        process.kill()
        process.wait(10)


def test_a_held_lock_names_its_holder_and_refuses_a_second(holder, tmp_path) -> None:
    lock = DriverLock(7, '/gripper', tmp_path)
    assert lock.holder() == f'pid {holder.pid}'
    assert not lock.acquire()
    # another namespace or another domain is another gripper
    for other in (DriverLock(7, '/left', tmp_path), DriverLock(8, '/gripper', tmp_path)):
        assert other.holder() is None
        assert other.acquire()
        other.release()


def test_the_lock_is_free_once_its_holder_is_killed(holder, tmp_path) -> None:
    lock = DriverLock(7, '/gripper', tmp_path)
    assert lock.holder() is not None
    holder.send_signal(signal.SIGKILL)
    holder.wait(10)
    assert lock.holder() is None
    assert lock.acquire()
    assert lock.holder() is None  # its own lock is no other driver
    lock.release()
    assert DriverLock(7, '/gripper', tmp_path).acquire()


def test_a_holder_in_another_network_namespace_is_another_host(holder, tmp_path) -> None:
    lock = DriverLock(7, '/gripper', tmp_path)
    with open(lock.path, 'r+') as stream:
        stream.write(f'{holder.pid} net:[1]\n')
        stream.truncate()
    assert lock.holder() is None


def test_without_a_usable_folder_the_lock_claims_nothing(tmp_path) -> None:
    blocked = tmp_path / 'file'
    blocked.write_text('not a folder')
    lock = DriverLock(7, '/gripper', blocked / 'locks')
    assert lock.holder() is None and lock.acquire()
    lock.release()


def test_the_file_name_keeps_nested_namespaces_apart(tmp_path) -> None:
    names = {DriverLock(3, space, tmp_path).path.name for space in ('/a/b', '/a_b', '/ab', '/')}
    assert len(names) == 4
    assert all(os.sep not in name for name in names)
