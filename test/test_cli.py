"""The adaptive-gripper command: every subcommand registered, with --help; bad input exits 2."""

import os
import subprocess
import sys

from adaptive_gripper.cli.main import SUBCOMMANDS
import pytest

COMMAND = os.path.join(os.path.dirname(sys.executable), 'adaptive-gripper')
CONTRACT = ('analyze', 'supports', 'simulate', 'bringup', 'experiment', 'demo')


def run(*args: str) -> subprocess.CompletedProcess:
    """Run the installed command with ``args``; capture its output."""
    return subprocess.run([COMMAND, *args], capture_output=True, text=True, timeout=120)


def test_contract_subcommands_are_registered():
    assert set(CONTRACT) <= set(SUBCOMMANDS)
    listed = run('--help')
    assert listed.returncode == 0
    for name in CONTRACT:
        assert name in listed.stdout


@pytest.mark.parametrize('name', sorted(SUBCOMMANDS))
def test_subcommand_help(name):
    shown = run(name, '--help')
    assert shown.returncode == 0, shown.stderr
    assert f'usage: adaptive-gripper {name}' in shown.stdout


@pytest.mark.parametrize('args', [('no-such-command',), (), ('analyze', '--no-such-flag'),
                                  ('simulate', '--scheme', 'sideways')])
def test_bad_arguments_exit_2_with_one_line(args):
    refused = run(*args)
    assert refused.returncode == 2
    lines = refused.stderr.strip().splitlines()
    assert len(lines) == 1, refused.stderr
    assert 'Traceback' not in refused.stderr
