"""
One driver per gripper: find a live ``gripper_driver`` on this ROS domain and namespace.

On this host a running driver holds a lock (``flock``) on a file named after its ROS domain and
namespace in :data:`LOCK_DIR`: a second one is refused at once, and the kernel frees the lock
when the process ends, however it ends (SIGKILL too). A driver in another network namespace
(another "host" on the same file system) does not count here.

The lock cannot see a driver on another host, in a container with a /tmp of its own (docker's
host network), or one that takes no lock, so a bring-up then also looks over DDS, for
:data:`DISCOVERY_WAIT` s (the driver's ``discovery_wait``, ``bringup --discovery-wait S``; 0
looks at the lock only, for a ROS domain nothing else uses, as CI's). Over DDS it pings
``<namespace>/gripper_driver/get_parameters`` (answered by rclpy itself) as soon as discovery
shows that service. A driver killed with SIGKILL stays known to DDS until its lease expires
(about 20 s) but answers nothing, and does not count. Two bring-ups starting at once on two
hosts see each other's probe node, ``gripper_driver_starting_<ns>_<pid>`` (the start time in
ns, the pid), and the later one gives way; on one host the first to take the lock wins.

Why the wait is as long as it is: Fast DDS announces a participant every 3 s. A new participant
is usually answered within 0.2 s of its first announcement, but in about half of the starts
measured on this machine (``bench/bench_discovery.py``) it first learnt of a running driver from
that driver's next periodic announcement, up to 3 s later (2.6 s at most in 20 fresh processes,
3.0 s in 25; a participant that takes a just-freed participant slot is found late, and on a
loaded machine it took up to 3.3 s): 5 s leaves a margin.
"""

import contextlib
import fcntl
import os
from pathlib import Path
import tempfile
import threading
import time
from typing import Callable

from rcl_interfaces.srv import GetParameters
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor
import rclpy.node
from rclpy.task import Future

#: How long a bring-up looks for a running driver before it starts its own, s (wall time).
DISCOVERY_WAIT = 5.0
#: How long a driver found in the graph may take to answer a ping, s (sent again each 0.5 s).
PING_WAIT = 2.0
_PING_RESEND = 0.5
_PROBE = 'gripper_driver_starting'
DRIVER = 'gripper_driver'
#: Where running drivers hold their locks (shared by the host's users: sticky, world-writable).
LOCK_DIR = Path(tempfile.gettempdir()) / 'adaptive_gripper-drivers'


def _discovery_off() -> bool:
    """Return whether ROS discovery is off (no participant of another process is found)."""
    environ = os.environ
    return (environ.get('ROS_AUTOMATIC_DISCOVERY_RANGE', '').strip().upper() == 'OFF'
            and not environ.get('ROS_STATIC_PEERS', '').strip(' ;'))


def _network_namespace() -> str:
    try:
        return os.readlink('/proc/self/ns/net')
    except OSError:
        return ''


class DriverLock:
    """
    This host's claim that one process runs the driver of a namespace on a ROS domain.

    :param domain: the ROS domain ID
    :param namespace: the driver's resolved namespace ('/gripper')
    :param folder: where the lock files are (:data:`LOCK_DIR`)
    """

    def __init__(self, domain: int, namespace: str, folder: 'Path | None' = None) -> None:
        """Name the lock (nothing is opened before :meth:`holder` or :meth:`acquire`)."""
        name = namespace.strip('/').replace('/', '%') or '%'
        self.path = (folder or LOCK_DIR) / f'domain{int(domain)}_{name}.lock'
        self._fd: 'int | None' = None

    def _open(self) -> 'int | None':
        try:
            self.path.parent.mkdir(mode=0o1777, exist_ok=True)
            with contextlib.suppress(OSError):
                os.chmod(self.path.parent, 0o1777)
            try:
                fd = os.open(self.path, os.O_RDWR | os.O_CREAT, 0o666)
                with contextlib.suppress(OSError):
                    os.fchmod(fd, 0o666)
                return fd
            except PermissionError:
                return os.open(self.path, os.O_RDONLY)
        except OSError:
            return None

    def holder(self) -> 'str | None':
        """
        Return who holds the lock in this network namespace ('pid N', or '' unknown), or None.

        None also when the lock cannot be used here (no writable temporary folder).
        """
        if self._fd is not None:
            return None
        fd = self._open()
        if fd is None:
            return None
        try:
            fcntl.flock(fd, fcntl.LOCK_SH | fcntl.LOCK_NB)
        except BlockingIOError:
            pid, _, network = os.pread(fd, 256, 0).decode(errors='replace').partition(' ')
            if network.strip() and network.strip() != _network_namespace():
                return None
            return f'pid {pid}' if pid.isdigit() else ''
        except OSError:
            return None
        finally:
            os.close(fd)
        return None

    def acquire(self) -> bool:
        """Take the lock for this process's life (False: another process holds it)."""
        if self._fd is not None:
            return True
        fd = self._open()
        if fd is None:
            return True  # no lock on this host: the DDS look is all there is
        for attempt in range(5):
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
                break
            except BlockingIOError:
                # a look (:meth:`holder`) holds it shared for a moment; a driver holds it on
                if attempt == 4:
                    os.close(fd)
                    return False
                time.sleep(0.01)
        with contextlib.suppress(OSError):
            os.ftruncate(fd, 0)
            os.pwrite(fd, f'{os.getpid()} {_network_namespace()}\n'.encode(), 0)
        self._fd = fd
        return True

    def release(self) -> None:
        """Give the lock up (idempotent; the process's end gives it up too)."""
        if self._fd is not None:
            with contextlib.suppress(OSError):
                os.ftruncate(self._fd, 0)
            os.close(self._fd)
            self._fd = None


def _probe_name() -> str:
    return f'{_PROBE}_{time.time_ns()}_{os.getpid()}'


def _probe_order(name: str) -> 'tuple[int, int] | None':
    """Return (start time, pid) of a probe node's name, None for any other name."""
    fields = name[len(_PROBE) + 1:].split('_') if name.startswith(_PROBE + '_') else []
    if len(fields) != 2 or not all(field.isdigit() for field in fields):
        return None
    return int(fields[0]), int(fields[1])


def _already_runs(resolved: str, domain: int, where: str = '') -> str:
    return (f'a {DRIVER} already runs under {resolved} on ROS_DOMAIN_ID {domain}{where}: stop it '
            'first, or use another namespace (-r __ns:=/NAME) or ROS_DOMAIN_ID')


def resolved_namespace(context: Context, namespace: str) -> str:
    """Return ``namespace`` after the context's remappings (a global ``__ns`` rule)."""
    node = rclpy.node.Node(f'{DRIVER}_namespace_{os.getpid()}', namespace=namespace,
                           context=context, start_parameter_services=False, enable_rosout=False)
    try:
        return node.get_namespace()
    finally:
        node.destroy_node()


def claim_driver(context: Context, namespace: str, wait: float = DISCOVERY_WAIT,
                 note: 'Callable[[str], None] | None' = None,
                 cancel: 'threading.Event | None' = None
                 ) -> 'tuple[DriverLock | None, str | None]':
    """
    Look for a running driver (:func:`running_driver`); when there is none, claim the namespace.

    :param wait: how long to look over DDS, s (0: this host's lock only)
    :return: (the claim, to hold while the driver runs, None) or (None, why not to start);
        (None, None) when canceled
    """
    reason = running_driver(context, namespace, wait, note=note, cancel=cancel)
    if reason is not None or (cancel is not None and cancel.is_set()):
        return None, reason
    resolved, domain = resolved_namespace(context, namespace), context.get_domain_id()
    lock = DriverLock(domain, resolved)
    if not lock.acquire():
        holder = lock.holder()
        return None, (f'another bring-up is starting a {DRIVER} under {resolved} on '
                      f'ROS_DOMAIN_ID {domain}' + (f' ({holder} on this host)' if holder else ''))
    return lock, None


def running_driver(context: Context, namespace: str, wait: float = DISCOVERY_WAIT,
                   ping_wait: float = PING_WAIT,
                   note: 'Callable[[str], None] | None' = None,
                   cancel: 'threading.Event | None' = None) -> 'str | None':
    """
    Look for a live gripper_driver in ``namespace`` (after the context's remappings).

    First this host's lock (at once), then DDS for ``wait`` s: the driver's parameter service
    is pinged as soon as discovery shows it (before the node's name
    reaches the graph, which takes longer), again every 0.5 s without a reply.

    :param context: an initialised context (the bring-up's own: its participant then carries
        what discovery found over to the driver)
    :param namespace: the namespace the driver would take (global ``__ns`` remaps apply)
    :param wait: how long to look over DDS, s (0: only this host's lock)
    :param ping_wait: how long a driver found may take to answer (also past ``wait``), s
    :param note: called with a line for the log when a driver that discovery shows does not
        answer
    :param cancel: set (a stop signal): stop looking at once
    :return: why a driver must not start here, in one line, or None (also when canceled)
    """
    if _discovery_off():
        return None
    domain = context.get_domain_id()
    resolved = resolved_namespace(context, namespace)
    holder = DriverLock(domain, resolved).holder()
    if holder is not None:
        return _already_runs(resolved, domain, f' ({holder} on this host)' if holder else '')
    if wait <= 0.0:
        return None
    probe = rclpy.node.Node(_probe_name(), namespace=namespace, context=context,
                            start_parameter_services=False)
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(probe)
    mine = _probe_order(probe.get_name())
    client = probe.create_client(GetParameters, f'{resolved.rstrip("/")}/{DRIVER}/get_parameters')
    ping: 'Future | None' = None
    resend = end = time.monotonic() + wait
    try:
        while not (cancel is not None and cancel.is_set()):
            now = time.monotonic()
            if ping is not None and ping.done():
                return _already_runs(resolved, domain)
            if now >= end:
                break
            if client.service_is_ready() and (ping is None or now >= resend):
                if ping is None:
                    end = max(end, now + ping_wait)
                else:
                    client.remove_pending_request(ping)
                ping = client.call_async(GetParameters.Request())
                resend = now + _PING_RESEND
            earlier = [name for name, space in probe.get_node_names_and_namespaces()
                       if space == resolved and (_probe_order(name) or mine) < mine]
            if earlier:
                return (f'another bring-up is starting a {DRIVER} under {resolved} on '
                        f'ROS_DOMAIN_ID {domain} ({earlier[0]})')
            executor.spin_once(timeout_sec=0.05)
        if ping is not None and note is not None:
            note(f'a {DRIVER} under {resolved} is known to DDS but does not answer (killed?): '
                 'taken as gone')
        return None
    finally:
        probe.destroy_client(client)
        executor.shutdown()
        probe.destroy_node()
