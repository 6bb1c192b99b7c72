"""
Silence what the C libraries print, and load pybullet (and its BulletClient) silently.

pybullet prints its build time on import and importer warnings when it reads a URDF, which would
spoil the JSON that commands write on stdout and their one-line errors on stderr. Every module
of the simulation takes pybullet from here, so that its first import is a silent one.
"""

import contextlib
import ctypes
import os
import sys
from typing import Iterator


@contextlib.contextmanager
def quiet_output() -> Iterator[None]:
    """Send what the C library prints on stdout and stderr meanwhile to /dev/null."""
    sys.stdout.flush()
    sys.stderr.flush()
    saved = [os.dup(1), os.dup(2)]
    try:
        with open(os.devnull, 'w') as sink:
            os.dup2(sink.fileno(), 1)
            os.dup2(sink.fileno(), 2)
            try:
                yield
            finally:
                ctypes.CDLL(None).fflush(None)
                os.dup2(saved[0], 1)
                os.dup2(saved[1], 2)
    finally:
        for descriptor in saved:
            os.close(descriptor)


with quiet_output():
    import pybullet
    from pybullet_utils.bullet_client import BulletClient

__all__ = ['BulletClient', 'pybullet', 'quiet_output']
