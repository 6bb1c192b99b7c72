"""
The ament lint rules as tests: flake8 (line length 99, single quotes) and pep257.

Each linter runs in its own process: flake8 forks worker processes, and forking a test process
that other tests left with DDS threads can deadlock the children.
"""

import os
import subprocess
import sys

import pytest

TOP = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PATHS = [os.path.join(TOP, name) for name in
         ('adaptive_gripper', 'test', 'bench', 'launch', 'scripts', 'setup.py') if
         os.path.exists(os.path.join(TOP, name))]


def run_linter(module: str) -> subprocess.CompletedProcess:
    """Run ``python -m <module> PATHS`` (an ament linter) and capture its report."""
    return subprocess.run([sys.executable, '-m', module, *PATHS], capture_output=True,
                          text=True, timeout=240, cwd=TOP)


@pytest.mark.slow
@pytest.mark.flake8
@pytest.mark.linter
def test_flake8():
    report = run_linter('ament_flake8.main')
    assert report.returncode == 0, f'code style errors:\n{report.stdout}{report.stderr}'


@pytest.mark.slow
@pytest.mark.linter
@pytest.mark.pep257
def test_pep257():
    report = run_linter('ament_pep257.main')
    assert report.returncode == 0, f'docstring errors:\n{report.stdout}{report.stderr}'
