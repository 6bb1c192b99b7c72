"""The package's file locator under its older name; see :mod:`adaptive_gripper.files`."""

from adaptive_gripper.files import config_path, share_path

__all__ = ['config_path', 'share_path']
