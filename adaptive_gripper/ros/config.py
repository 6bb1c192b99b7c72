"""ROS arguments that load the package's shipped node configuration (``config/*.yaml``)."""

from adaptive_gripper.files import config_path


def node_parameter_args(*names: str) -> list[str]:
    """
    Return ``--params-file`` ROS arguments for config files such as 'gripper_driver.yaml'.

    :raises FileNotFoundError: a file is neither in the source tree nor in the installed share
    """
    args: list[str] = []
    for name in names:
        args += ['--params-file', str(config_path(name))]
    return args
