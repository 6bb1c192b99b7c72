"""
Run ``adaptive-gripper bringup`` in a child process (experiment, demo, tests, bench).

The child gets its own ROS_DOMAIN_ID unless told otherwise, so it cannot meet another bring-up on
the machine, and is stopped with SIGTERM (then SIGKILL after a grace period) so that no process
is left behind. Should the parent die without stopping it (SIGKILL), the kernel sends the child
SIGTERM (``PR_SET_PDEATHSIG``, Linux): the child stops when the thread that started it ends, so
start it from a thread that lives as long as the child should (the main thread).
"""

import os
from pathlib import Path
import signal
import subprocess
import sys
import tempfile
from typing import IO


#: The environment variable that tells a bring-up its parent's pid: it stops when that one dies.
PARENT_VARIABLE = 'ADAPTIVE_GRIPPER_PARENT_PID'


#: What a bring-up logs once its nodes exist.
READY_LINE = 'bring-up ready'


def private_domain_id() -> int:
    """Return a ROS_DOMAIN_ID in 101..200 that depends on this process (away from 0 and tests)."""
    return 101 + os.getpid() % 100


class BringupProcess:
    """
    A ``bringup`` child process; use as a context manager.

    :param ros_args: extra ROS arguments, e.g. ['-p', 'design:=rigid']
    :param real_time_factor: passed as ``--real-time-factor`` (None: the config file's)
    :param domain_id: the child's ROS_DOMAIN_ID (None: inherit the caller's environment)
    :param discovery_wait: passed as ``--discovery-wait``: how long the child looks over DDS
        for a driver already running in its namespace, s (None: the config file's, 5 s; 0: only
        on this host, for a ROS domain nothing else uses)
    """

    def __init__(self, ros_args: 'list[str] | None' = None,
                 real_time_factor: 'float | None' = 0.0,
                 domain_id: 'int | None' = None,
                 discovery_wait: 'float | None' = None) -> None:
        """Prepare the command line and environment (nothing runs before :meth:`start`)."""
        self.command = [sys.executable, '-m', 'adaptive_gripper.cli.main', 'bringup']
        if real_time_factor is not None:
            self.command += ['--real-time-factor', repr(float(real_time_factor))]
        if discovery_wait is not None:
            self.command += ['--discovery-wait', repr(float(discovery_wait))]
        if ros_args:
            self.command += ['--ros-args', *ros_args]
        self.env = dict(os.environ, **{PARENT_VARIABLE: str(os.getpid())})
        if domain_id is not None:
            self.env['ROS_DOMAIN_ID'] = str(domain_id)
        self.process: 'subprocess.Popen | None' = None
        self._log: 'IO[str] | None' = None
        self._text = ''

    def start(self) -> 'BringupProcess':
        """Start the child; its output goes to a temporary log (see :meth:`log`)."""
        self._log = tempfile.NamedTemporaryFile('w+', prefix='bringup-', suffix='.log',
                                                delete=False)
        self.process = subprocess.Popen(self.command, env=self.env, stdout=self._log,
                                        stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL)
        return self

    def alive(self) -> bool:
        """Return whether the child still runs."""
        return self.process is not None and self.process.poll() is None

    def ready(self) -> bool:
        """Return whether the child has created its nodes (it logs 'bring-up ready')."""
        return READY_LINE in self.log()

    def log(self) -> str:
        """Return what the child has printed so far."""
        if self._log is None:
            return self._text
        self._log.flush()
        return Path(self._log.name).read_text(encoding='utf-8', errors='replace')

    def stop(self, grace: float = 10.0) -> 'int | None':
        """Stop the child with SIGTERM, SIGKILL after ``grace`` s; return its exit status."""
        if self.process is None:
            return None
        if self.process.poll() is None:
            self.process.send_signal(signal.SIGTERM)
            try:
                self.process.wait(grace)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait(grace)
        if self._log is not None:
            self._text = self.log()
            self._log.close()
            os.unlink(self._log.name)
            self._log = None
        return self.process.returncode

    def __enter__(self) -> 'BringupProcess':
        """Start the child."""
        return self.start()

    def __exit__(self, *exc_info: object) -> None:
        """Stop the child."""
        self.stop()
