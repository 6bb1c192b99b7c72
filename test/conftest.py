"""Shared fixtures: every test that starts DDS participants gets its own ROS_DOMAIN_ID."""

import itertools
import os

import pytest

# Domain IDs 1..100 are safe for participant port ranges on Linux; spread runs apart by pid so
# that two suites running at once on one machine are unlikely to meet.
_DOMAINS = itertools.count()


def next_domain_id() -> int:
    """Return a ROS_DOMAIN_ID not used before by this test process."""
    return 1 + (os.getpid() * 7 + next(_DOMAINS)) % 100


@pytest.fixture
def ros_domain_id(monkeypatch: pytest.MonkeyPatch) -> int:
    """Set a fresh ROS_DOMAIN_ID in the environment (also inherited by subprocesses)."""
    domain = next_domain_id()
    monkeypatch.setenv('ROS_DOMAIN_ID', str(domain))
    monkeypatch.delenv('ROS_LOCALHOST_ONLY', raising=False)
    monkeypatch.setenv('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
    return domain
