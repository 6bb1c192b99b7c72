"""The launch file and the node configuration files, checked without a ROS launch install."""

import ast
from pathlib import Path
import py_compile

from adaptive_gripper.nodes import driver, estimator
import yaml

TOP = Path(__file__).resolve().parents[1]


def flatten(mapping, prefix=''):
    """Return {'a.b': value} for nested {'a': {'b': value}}."""
    items = {}
    for name, value in mapping.items():
        if isinstance(value, dict):
            items.update(flatten(value, f'{prefix}{name}.'))
        else:
            items[f'{prefix}{name}'] = value
    return items


def test_launch_file_compiles_and_names_installed_executables(tmp_path):
    launch = TOP / 'launch' / 'bringup.launch.py'
    py_compile.compile(str(launch), cfile=str(tmp_path / 'launch.pyc'), doraise=True)
    tree = ast.parse(launch.read_text())
    names = {node.name for node in tree.body if isinstance(node, ast.FunctionDef)}
    assert 'generate_launch_description' in names
    strings = {node.value for node in ast.walk(tree)
               if isinstance(node, ast.Constant) and isinstance(node.value, str)}
    setup = (TOP / 'setup.py').read_text()
    assert 'gripper_driver' in strings
    for executable in ('gripper_driver', 'locating_estimator'):
        assert f"'{executable} = adaptive_gripper.nodes." in setup
    for config in ('gripper_driver.yaml', 'locating_estimator.yaml'):
        assert config in strings and (TOP / 'config' / config).is_file()


def test_config_files_hold_every_declared_parameter_with_its_default():
    for name, module in (('gripper_driver', driver), ('locating_estimator', estimator)):
        data = yaml.safe_load((TOP / 'config' / f'{name}.yaml').read_text())
        values = flatten(data[name]['ros__parameters'])
        specs = {spec.name: spec for spec in module.PARAMETERS}
        assert set(values) == set(specs), name
        for key, value in values.items():
            # same type as the declared default (a YAML int for a float would be refused)
            assert type(value) is type(specs[key].default), key
            assert value == specs[key].default, key
            assert specs[key].reason(value) is None, key
