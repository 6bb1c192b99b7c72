"""The adaptive-gripper command: every subcommand registered, with --help; bad input exits 2."""

import json
import math
import os
import subprocess
import sys

from adaptive_gripper.cli.main import SUBCOMMANDS
import pytest

COMMAND = os.path.join(os.path.dirname(sys.executable), 'adaptive-gripper')
CONTRACT = ('analyze', 'supports', 'simulate', 'bringup', 'experiment', 'demo')
TOP = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SIM_RIGID = os.path.join(TOP, 'config', 'sim_rigid.yaml')


def run(*args: str) -> subprocess.CompletedProcess:
    """Run the installed command on this source tree with ``args``; capture its output."""
    return subprocess.run([COMMAND, *args], capture_output=True, text=True, timeout=120,
                          env=dict(os.environ, PYTHONPATH=TOP))


def test_contract_subcommands_are_registered():
    assert set(CONTRACT) <= set(SUBCOMMANDS)
    listed = run('--help')
    assert listed.returncode == 0
    for name in CONTRACT:
        assert name in listed.stdout


@pytest.mark.slow
@pytest.mark.parametrize('name', sorted(SUBCOMMANDS))
def test_subcommand_help(name):
    shown = run(name, '--help')
    assert shown.returncode == 0, shown.stderr
    assert f'usage: adaptive-gripper {name}' in shown.stdout


@pytest.mark.parametrize('args, reason', [
    (('no-such-command',), 'invalid choice'), ((), 'required'),
    (('analyze', '--no-such-flag'), 'unrecognized'),
    (('simulate', '--scheme', 'sideways'), 'invalid choice'),
    (('simulate', '--part', 'C', '--radius', '1e-300'), 'radius = 1e-300 m is outside'),
    (('analyze', '--plot', ''), '--plot needs a folder name'),
    (('simulate', '--part', 'C', '--render', ''), '--render needs a folder name'),
    (('simulate', '--part', 'T2', '--config', SIM_RIGID, '--design', 'adaptive'),
     'contradicts'),
    (('simulate', '--part', 'T2', '--config', SIM_RIGID, '--scheme', 'joint_b_fixed'),
     'needs joint B'),
    (('simulate', '--part', 'T2', '--design', 'rigid', '--estimator', 'model'),
     'need the adaptive design'),
    (('simulate', '--part', 'T1', '--estimator', 'camera'), 'invalid choice'),
    (('simulate', '--part', 'T1', '--plot', '/nonexistent/folder/t.png'),
     "--plot '/nonexistent/folder/t.png': no folder /nonexistent/folder"),
    (('grasp', '--part', 'T1', '--plot', '/nonexistent/folder/t.png'), 'no folder'),
    (('grasp', '--part', 'T1', '--namespace', 'bad-ns'),
     "--namespace 'bad-ns': namespace must not contain characters other than"),
    (('monitor', '--namespace', '/gripper//left'), 'must not contain repeated'),
    (('experiment', '--namespace', '/1st'), 'must not have a token that starts with a number'),
    (('experiment', '--discovery-wait', 'nan'), '--discovery-wait must be within [0, 60] s'),
    (('simulate', '--part', 'T1', '--yaw', '-1e-3', '--offset', '-1e-3'),
     'offset -0.001 m is outside'),
])
def test_bad_arguments_exit_2_with_one_line(args, reason):
    refused = run(*args)
    assert refused.returncode == 2
    lines = refused.stderr.strip().splitlines()
    assert len(lines) == 1, refused.stderr
    assert 'Traceback' not in refused.stderr
    assert reason in lines[0]
    assert refused.stdout == ''
    assert '/project/src' not in refused.stderr


@pytest.mark.parametrize('value', ['-1e-3', '-1E-3', '-.5', '-2.', '-inf', '-3'])
def test_a_negative_number_is_a_value_not_an_option(value):
    from adaptive_gripper.cli.main import build_parser
    args = build_parser('grasp').parse_args(['grasp', '--part', 'T1', '--yaw', value])
    assert args.yaw == float(value)


def test_simulate_names_the_design_of_its_config():
    # 1 s is too short for the rigid jaw to take T2 (it is still adapting): exit 1, a timeout.
    short = ('simulate', '--part', 'T2', '--config', SIM_RIGID, '--timeout', '1')
    text = run(*short)
    assert text.returncode == 1, text.stderr
    assert text.stdout.startswith('rigid gripper, part T2'), text.stdout
    answer = run(*short, '--json')
    assert answer.returncode == 1, answer.stderr
    data = json.loads(answer.stdout)
    assert data['design'] == 'rigid' and data['error'] == 'timeout' and not data['success']


@pytest.mark.slow
def test_simulate_on_the_model_alone_locates_t1():
    data = json.loads(run('simulate', '--part', 'T1', '--scheme', 'joint_b_fixed',
                          '--estimator', 'model', '--json').stdout)
    assert data['success'] and data['error'] == '', data
    assert data['estimator'] == 'model' and 'compare' not in data
    names = [name for _, name in data['stages']]
    assert names == ['APPROACH', 'ADAPTING', 'LOCATING', 'LOCATED']
    assert data['final_state']['source'] == 'model' and data['final_state']['rank'] == 6
    # With joint B free the motor shows no step at S: the model says so, never located.
    free = run('simulate', '--part', 'T1', '--estimator', 'model', '--json')
    data = json.loads(free.stdout)
    assert free.returncode == 1 and not data['success'] and data['error'] == 'stalled'
    assert 'no sign of the stop S' in data['message']
    compared = json.loads(run('simulate', '--part', 'T1', '--scheme', 'joint_b_fixed',
                              '--estimator', 'model', '--compare', '--json').stdout)
    other = compared['compare']
    assert compared['success'] and other['source'] == 'contacts'
    assert [name for _, name in other['stages']][-1] in ('LOCATED', 'CLAMPED')
    # The share of the grasp's samples on which both sources said the same stage: a whole
    # number of the samples, and not all of them (with joint B locked the contact source sees
    # Stage 1 longer than the model: docs/sim/sensorless.md).
    agreement, ticks = other['stage_agreement'], other['ticks']
    assert ticks > 0 and abs(agreement * ticks - round(agreement * ticks)) < 1e-9
    assert 0.0 < agreement < 1.0


def test_stage_agreement_is_the_share_of_samples_with_one_stage():
    from types import SimpleNamespace
    from adaptive_gripper.locating.sources import stage_agreement

    def sample(mine: int, theirs: 'int | None') -> tuple:
        other = None if theirs is None else SimpleNamespace(stage=theirs)
        return 0.0, SimpleNamespace(stage=mine), other
    # 3 of the 4 compared samples agree; a sample the shadow did not follow is not compared.
    samples = [sample(1, 1), sample(2, 1), sample(2, 2), sample(3, None), sample(4, 4)]
    assert stage_agreement(samples) == 0.75
    assert math.isnan(stage_agreement([sample(1, None)]))


def test_record_refuses_to_overwrite_a_file_and_leaves_it_as_it_was(tmp_path):
    path = tmp_path / 'kept.mcap'
    path.write_bytes(b'an earlier recording')
    refused = run('record', str(path), '--wait', '0.1')
    assert refused.returncode == 2
    assert refused.stderr.strip().splitlines() == [
        f'adaptive-gripper record: error: {path}: the file exists (--overwrite replaces it)']
    assert path.read_bytes() == b'an earlier recording'
