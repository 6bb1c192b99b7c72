"""Where the packaged configuration and URDF files are (no rclpy, no pybullet)."""

from pathlib import Path

PACKAGE = 'adaptive_gripper'

# The source checkout (an editable install runs from it): <repo>/adaptive_gripper/hardware/.
_SOURCE_ROOT = Path(__file__).resolve().parents[2]


def share_path(folder: str, name: str) -> Path:
    """
    Return the packaged file ``folder/name``: the source tree's, else the installed share's.

    :param folder: 'config' or 'urdf'
    :param name: the file name, e.g. 'motor.yaml'
    :raises FileNotFoundError: when neither location has it
    """
    candidate = _SOURCE_ROOT / folder / name
    if candidate.is_file():
        return candidate
    try:
        from ament_index_python.packages import get_package_share_directory
        installed = Path(get_package_share_directory(PACKAGE)) / folder / name
    except (ImportError, LookupError, ValueError):
        installed = None
    if installed is not None and installed.is_file():
        return installed
    raise FileNotFoundError(f'{folder}/{name} not found in {_SOURCE_ROOT} nor in the installed '
                            f'share of {PACKAGE}')


def config_path(name: str) -> Path:
    """Return the packaged config file ``name`` (see :func:`share_path`)."""
    return share_path('config', name)
