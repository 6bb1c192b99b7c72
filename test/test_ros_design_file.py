"""
A bring-up that loads an optimised design file grasps as the optimiser measured it.

``bringup --ros-args -p design_file:=FILE`` in a child process (its own ROS_DOMAIN_ID, the
simulation as fast as possible); a client spawns T1 and grasps it through the Grasp action. The
design is the small study's best (docs/sim/optimize_small: a longer crank, a stiffer spring at B,
a faster drive): its location time must be the one the study recorded for that grasp, not the
shipped design's. The driver closes at the design's supply (``close_voltage`` 0, the default), as
the study did; a closing voltage above that supply is refused in one line.
"""

import csv
import json
from pathlib import Path
import subprocess
import sys

from adaptive_gripper.cli.bringup_process import BringupProcess
from adaptive_gripper.hardware.design import load_design
from adaptive_gripper.ros.client import client_session, make_goal, preset_part
from adaptive_gripper_interfaces.action import Grasp
import pytest

RECORD = Path(__file__).resolve().parents[1] / 'docs' / 'sim' / 'optimize_small'
OFFSET = 0.03


def _recorded(label: str) -> float:
    """Return the location time of T1, joint B locked, at OFFSET in the grasps of ``label``."""
    with open(RECORD / 'grasps.csv', newline='') as stream:
        rows = [row for row in csv.DictReader(stream)
                if row['label'] == label and row['part'] == 'T1'
                and row['scheme'] == 'joint_b_fixed' and float(row['offset']) == OFFSET
                and float(row['yaw']) == 0.0]
    assert len(rows) == 1 and rows[0]['success'] == 'true', rows
    return float(rows[0]['location_time'])


def test_a_bringup_loads_a_design_file_and_grasps_as_the_optimiser_measured(ros_domain_id):
    path = RECORD / 'best_design.yaml'
    trial = path.read_text().split(': trial ', 1)[1].split()[0]
    voltage = load_design(path)['drive']['supply_voltage']
    best = _recorded(f'trial {trial}:tuning')
    # The shipped design takes another time for this grasp: equal times would prove nothing.
    done = subprocess.run([sys.executable, '-m', 'adaptive_gripper.cli.main', 'simulate',
                           '--part', 'T1', '--scheme', 'joint_b_fixed', '--offset', str(OFFSET),
                           '--timeout', '3.0', '--json'], capture_output=True, text=True,
                          timeout=120.0)
    assert done.returncode == 0, done.stderr
    assert abs(json.loads(done.stdout)['location_time'] - best) > 0.05
    assert voltage != 12.0
    with BringupProcess(real_time_factor=0.0, ros_args=['-p', f'design_file:={path}'],
                        discovery_wait=0.0) as bringup, \
            client_session('test_design_file') as client:
        assert client.wait_for_driver(30.0), bringup.log()
        assert client.driver_parameter('design_file') == str(path)
        assert client.driver_parameter('close_voltage') == 0.0
        assert client.spawn(preset_part('T1'), OFFSET).success
        result = client.grasp(make_goal(preset_part('T1'), 'joint_b_fixed', timeout=3.0),
                              timeout=60.0)
        assert result.success and result.error_code == Grasp.Result.ERROR_NONE, result.message
        # In the simulation's clock: the grasp of the study's best trial, to its 1 ms rounding.
        assert result.location_time == pytest.approx(best, abs=1.5e-3), bringup.log()
        assert not bringup.log().count('Traceback')


def test_a_closing_voltage_above_the_designs_supply_is_refused_in_one_line(ros_domain_id):
    done = subprocess.run([sys.executable, '-m', 'adaptive_gripper.cli.main', 'bringup',
                           '--discovery-wait', '0', '--ros-args', '-p', 'close_voltage:=13.0'],
                          capture_output=True, text=True, timeout=120.0)
    assert done.returncode == 2, done.stderr
    lines = [line for line in done.stderr.splitlines() if line.strip()]
    assert len(lines) == 1 and "above the drive's supply of 12 V" in lines[0], done.stderr
