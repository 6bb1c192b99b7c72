"""The ament lint rules as tests: flake8 (line length 99, single quotes) and pep257."""

import os

from ament_flake8.main import main_with_errors
from ament_pep257.main import main as pep257_main
import pytest

TOP = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PATHS = [os.path.join(TOP, name) for name in
         ('adaptive_gripper', 'test', 'bench', 'launch', 'setup.py') if
         os.path.exists(os.path.join(TOP, name))]


@pytest.mark.flake8
@pytest.mark.linter
def test_flake8():
    rc, errors = main_with_errors(argv=PATHS)
    assert rc == 0, f'Found {len(errors)} code style errors / warnings:\n' + '\n'.join(errors)


@pytest.mark.linter
@pytest.mark.pep257
def test_pep257():
    rc = pep257_main(argv=PATHS)
    assert rc == 0, 'Found code style errors / warnings'
