"""
The pybullet simulation: Table I's effect, determinism, contacts, mobility, failures, clients, CLI.

The eight preset grasps run once per test session (about 8 s of simulated time).
"""

import gc
import json
import math
import os
import signal
import subprocess
import sys

from adaptive_gripper.cli.main import main
from adaptive_gripper.experiments.run import driver_settings, run_grasp
from adaptive_gripper.experiments.sensorless import support_truth
from adaptive_gripper.files import share_path
from adaptive_gripper.hardware.interface import HardwareError
from adaptive_gripper.locating.locator import part_symmetry
from adaptive_gripper.locating.stages import STAGE_NAMES, StageConfig
from adaptive_gripper.parts import make_part, preset
from adaptive_gripper.sim.backend import create_simulation
from adaptive_gripper.sim.model import build_model
import numpy as np
import pybullet
import pytest

PARTS = ('T1', 'T2', 'C', 'P')
SCHEMES = ('basic', 'joint_b_fixed')
ORDER = {name: code for code, name in STAGE_NAMES.items()}


@pytest.fixture(scope='module')
def gripper():
    sim = create_simulation('adaptive')
    yield sim
    sim.close()


@pytest.fixture(scope='module')
def table(gripper) -> dict:
    """Each preset in each scheme, with the locating states seen at every control period."""
    runs = {}
    for part in PARTS:
        for scheme in SCHEMES:
            seen = []
            run = run_grasp(gripper, preset(part), scheme, 0.03,
                            on_progress=lambda wall, state, snap: seen.append(snap))
            runs[part, scheme] = (run, seen)
    return runs


#: Table I's grasps (a = 30 mm) that the simulated gripper does not locate: the contact link
#: rolls P over, with joint B fixed as it reaches S, with joint B free before it (docs/sim/
#: adaptive.md, Table I).
NOT_LOCATED = {('P', 'basic'), ('P', 'joint_b_fixed')}
LOCATED_GRASPS = [(part, scheme) for part in PARTS for scheme in SCHEMES
                  if (part, scheme) not in NOT_LOCATED]


@pytest.mark.parametrize(('part', 'scheme'), LOCATED_GRASPS)
def test_table_one_grasps_are_located(table, part: str, scheme: str) -> None:
    run, seen = table[part, scheme]
    assert run.success, run.message
    assert run.error == '' and 0 < run.location_time < run.sim_time
    assert seen[-1].stage >= ORDER['LOCATED']


@pytest.mark.parametrize(('part', 'scheme'), sorted(NOT_LOCATED))
def test_a_part_rolled_over_at_s_is_never_located(table, part: str, scheme: str) -> None:
    run, seen = table[part, scheme]
    assert not run.success and run.error in ('tipped', 'stalled'), run.message
    # A LOCATED sample only while the stage machine's drop_time has not run out since the first
    # sample that lost the location (the stage's documented hysteresis), never otherwise.
    drop = StageConfig().drop_time + driver_settings().period + 1e-9
    located_at = [snap.stamp for snap in seen if snap.observation.located]
    for snap in seen:
        if snap.stage in (ORDER['LOCATED'], ORDER['CLAMPED']):
            assert any(0 <= snap.stamp - stamp <= drop for stamp in located_at), snap
    assert seen[-1].rank < 6, seen[-1]


@pytest.mark.parametrize('part', sorted({part for part, _ in LOCATED_GRASPS
                                         if (part, 'basic') in LOCATED_GRASPS
                                         and (part, 'joint_b_fixed') in LOCATED_GRASPS}))
def test_joint_b_fixed_locates_faster_table_one(table, part: str) -> None:
    basic = table[part, 'basic'][0].location_time
    fixed = table[part, 'joint_b_fixed'][0].location_time
    assert fixed < basic


@pytest.mark.parametrize(('part', 'scheme'), LOCATED_GRASPS)
def test_stages_in_order(table, part: str, scheme: str) -> None:
    stages = table[part, scheme][0].stages
    codes = [ORDER[name] for _, name in stages]
    assert codes[0] == ORDER['APPROACH'] and codes[-1] >= ORDER['LOCATED']
    # In order up to the first location; after it the part may lose its clamp (back to
    # LOCATED) or the stop (back to LOCATING, the drive closing again), nothing below.
    first = codes.index(ORDER['LOCATED'])
    assert codes[:first + 1] == sorted(codes[:first + 1]), stages
    assert min(codes[first:]) >= ORDER['LOCATING'], stages
    times = [t for t, _ in stages]
    assert times == sorted(times)


@pytest.mark.parametrize('offset', (0.03, 0.02))
@pytest.mark.parametrize('part', ('T1', 'T2'))
def test_a_sliding_part_shows_the_engines_supports_and_the_free_motion_along_the_guide(
        gripper, table, part, offset) -> None:
    # From the contacts alone (no simulator pose): a prism dragged along the guide shows its
    # guide and wall supports (rank 5) in part of the samples, its end face on the wall along
    # one edge (rank 4) in the others, as the engine's contacts have it (docs/sim/adaptive.md,
    # Limits); off the stop, the one free motion of rank 5 is the slide along X. a = 30 mm is
    # Table I's placement, 20 mm one the locator was not tuned on; there each sample's rank is
    # checked against the simulator's truth of that tick.
    for scheme in SCHEMES:
        truths = []
        if offset == 0.03:
            seen = table[part, scheme][1]
        else:
            seen = []

            def record(wall, state, snap):
                seen.append(snap)
                truths.append(support_truth(gripper)['rank'])
            run_grasp(gripper, preset(part), scheme, offset, on_progress=record)
        sliding = [k for k, s in enumerate(seen) if s.stage_name == 'LOCATING']
        ranks = [seen[k].rank for k in sliding]
        assert ranks.count(5) > len(ranks) / 4, ranks
        for k in sliding:
            snap = seen[k]
            if snap.rank == 5 and not snap.observation.on_stop:
                assert abs(snap.free_motions[0][0]) > 0.9
            if truths:
                assert snap.rank == truths[k], (k, snap.rank, truths[k])


def test_two_runs_give_the_same_location_time() -> None:
    results = []
    for _ in range(2):
        sim = create_simulation('adaptive')
        try:
            run = run_grasp(sim, preset('T2'), 'joint_b_fixed', 0.03)
            results.append((run.location_time, run.gaps[-1], sim.probe.pose()[0].tolist()))
        finally:
            sim.close()
    assert results[0] == results[1]


def test_contact_normals_are_unit_and_point_into_the_part(gripper) -> None:
    checked = []

    def check(wall, state, snap) -> None:
        centre = gripper.probe.pose()[0]
        for contact in state.contacts:
            assert np.linalg.norm(contact['normal']) == pytest.approx(1.0, abs=1e-9)
            assert np.dot(centre - contact['position'], contact['normal']) > 0, contact
            assert contact['normal_force'] >= 0.0
            checked.append(str(contact['body']))

    run_grasp(gripper, preset('P'), 'basic', 0.02, on_progress=check)
    assert {'guide', 'wall', 'stop', 'contact_link'} <= set(checked)


def test_the_probe_tells_of_the_placed_part_and_of_none_without_one(gripper) -> None:
    gripper.spawn_part(preset('T1'), 0.02)
    probe = gripper.probe
    assert probe.part == preset('T1') and probe.body == gripper.part_body
    assert probe.gap() == pytest.approx(0.02, abs=1e-3)
    assert probe.stop_truth() == (False, pytest.approx(probe.gap() - 0.001, abs=1e-3))
    # Placed with its end face on the wall: the engine has it touching, its gap nought.
    assert probe.wall_truth() == (True, pytest.approx(0.0, abs=3e-4))
    assert probe.symmetry() is None
    gripper.reset()
    with pytest.raises(HardwareError, match='no part'):
        gripper.probe


def test_locking_joint_b_removes_one_degree_of_freedom(gripper) -> None:
    gripper.reset()
    assert gripper.mechanism_dof() == 3  # the paper's mobility with the contact replaced
    gripper.set_joint_b_locked(True)
    assert gripper.mechanism_dof() == 2
    gripper.set_joint_b_locked(False)
    assert gripper.mechanism_dof() == 3


def test_part_out_of_reach_fails_with_its_reason_in_bounded_time(gripper) -> None:
    run = run_grasp(gripper, make_part('C', radius=0.008), 'basic', 0.11, timeout=5.0)
    assert not run.success and run.error == 'no_contact'
    assert 'no contact within reach' in run.message
    assert run.sim_time < 5.0
    assert run.stages[-1][1] == 'FAILED'


def test_bad_placement_is_refused(gripper) -> None:
    with pytest.raises(ValueError, match='offset'):
        gripper.spawn_part(preset('T1'), -0.01)
    with pytest.raises(ValueError, match='height'):
        gripper.spawn_part(make_part('C', radius=0.03), 0.01)


def test_rigid_design_has_no_joint_b_and_locates_a_small_cylinder() -> None:
    sim = create_simulation('rigid')
    try:
        assert sim.mechanism_dof() == 1
        with pytest.raises(Exception, match='joint B'):
            sim.set_joint_b_locked(True)
        run = run_grasp(sim, make_part('C', radius=0.012), 'basic', 0.01)
        assert run.success, run.message
    finally:
        sim.close()


def _connected() -> set[int]:
    """Return the ids of the pybullet clients connected in this process."""
    return {client for client in range(64) if pybullet.isConnected(client)}


def test_closed_and_dropped_simulations_leave_no_client_behind() -> None:
    before = _connected()
    for _ in range(20):
        create_simulation().close()
    assert _connected() == before
    first = create_simulation()
    first.close()
    # The next client may take the id the first had: a second close must leave it connected.
    second = create_simulation()
    first.close()
    assert second.client.isConnected()
    second.close()
    assert _connected() == before
    dropped = create_simulation()
    assert len(_connected()) == len(before) + 1
    del dropped
    gc.collect()
    assert _connected() == before


@pytest.mark.parametrize('design', ('adaptive', 'rigid'))
def test_the_installed_urdf_is_the_generated_one(design: str) -> None:
    text = share_path('urdf', f'{design}_gripper.urdf').read_text()
    assert text == build_model(design=design).urdf
    joints = {'adaptive': ('joint_o', 'joint_b', 'joint_f'), 'rigid': ('joint_n',)}[design]
    for name in joints:
        assert f'<joint name="{name}" type="revolute">' in text


def test_simulate_command_answers_as_the_contract_says(capsys, tmp_path) -> None:
    assert main(['simulate', '--part', 'T2', '--scheme', 'joint_b_fixed', '--json',
                 '--render', str(tmp_path)]) == 0
    result = json.loads(capsys.readouterr().out)
    assert {'success', 'location_time', 'sim_time', 'wall_time', 'stages', 'error'} <= set(result)
    assert result['success'] and result['error'] == ''
    assert math.isfinite(result['location_time']) and result['stages'][0] == [0.0, 'APPROACH']
    assert sorted(p.name for p in tmp_path.iterdir()) == ['first_contact.png', 'mid_location.png',
                                                          'on_stop.png']


def test_simulate_bad_input_is_one_line_and_status_two(capsys) -> None:
    assert main(['simulate', '--part', 'T1', '--offset', 'nan']) == 2
    err = capsys.readouterr().err
    assert err.count('\n') == 1 and 'offset' in err
    assert main(['simulate', '--part', 'T1', '--offset', '0.2']) == 2
    assert main(['simulate', '--part', 'T1', '--design', 'rigid',
                 '--scheme', 'joint_b_fixed']) == 2


def test_a_round_prism_locates_like_a_cylinder(gripper) -> None:
    # 100 points on a circle of 10 mm (the part keeps at most 64 of them): the locator takes
    # its free turn about its own axis from the goal's section, as for a cylinder
    angles = np.linspace(0.0, 2.0 * np.pi, 100, endpoint=False)
    points = 0.01 * np.column_stack([np.cos(angles), np.sin(angles)])
    part = make_part('', 'prism', length=0.038, section=(points - points.min(axis=0)).tolist())
    assert part_symmetry(part) is not None
    assert part_symmetry(preset('T1')) is None
    run = run_grasp(gripper, part, 'basic', 0.03)
    assert run.success, run.message


def test_simulate_plots_the_timeline(tmp_path, capsys) -> None:
    picture = tmp_path / 'timeline.png'
    assert main(['simulate', '--part', 'T1', '--scheme', 'joint_b_fixed', '--plot',
                 str(picture)]) == 0
    assert picture.read_bytes()[:8] == b'\x89PNG\r\n\x1a\n' and picture.stat().st_size > 20000
    assert main(['simulate', '--part', 'T1', '--plot', str(tmp_path / 'timeline.jpg')]) == 2
    assert 'must end in .png' in capsys.readouterr().err


KILLED = """
from adaptive_gripper.sim.backend import create_simulation
gripper = create_simulation('adaptive')
gripper.reset()
print('ready', flush=True)
input()
"""


def test_a_killed_simulation_leaves_no_file_behind(tmp_path) -> None:
    # The URDF is on disk only while pybullet loads it (a SIGKILL cannot clean up after it).
    process = subprocess.Popen([sys.executable, '-c', KILLED], stdin=subprocess.PIPE,
                               stdout=subprocess.PIPE, text=True,
                               env=dict(os.environ, TMPDIR=str(tmp_path)))
    try:
        assert process.stdout.readline().strip() == 'ready'
        assert list(tmp_path.iterdir()) == []
    finally:
        process.send_signal(signal.SIGKILL)
        process.wait(10)
    assert list(tmp_path.iterdir()) == []
