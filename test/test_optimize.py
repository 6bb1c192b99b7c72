"""
Design optimisation: specifications, the linkage's variables and assembly, the study's runs.

The run tests start ``adaptive-gripper optimize`` in fresh processes on a small specification
(T1 with joint B locked, two gaps, six trials in generations of three, NSGA-II on the mean
location time and the envelope's width): on one and on two local workers, resumed after a
killed worker and after SIGTERM, and on a real Dask scheduler with two worker processes. The
trials and the best design must be the same every time.
"""

import csv
import json
import math
import os
from pathlib import Path
import re
import signal
import subprocess
import sys
import time

from adaptive_gripper.cli.main import main
from adaptive_gripper.experiments import optimize, optimize_spec
from adaptive_gripper.hardware.design import load_design
import numpy as np
import pytest
from test_sweep import stop_processes
import yaml

ROOT = Path(__file__).resolve().parents[1]
SHIPPED = sorted((ROOT / 'config' / 'optimize').glob('*.yaml'))
ENV = dict(os.environ, PYTHONPATH=os.pathsep.join(
    [str(ROOT)] + [p for p in os.environ.get('PYTHONPATH', '').split(os.pathsep) if p]))
DASK = Path(sys.executable).with_name('dask')

#: The machinery tests' engine (test/data/sim_adaptive_fast.yaml: see its header).
FAST_ENGINE = str(ROOT / 'test' / 'data' / 'sim_adaptive_fast.yaml')
SMALL = {
    'config': FAST_ENGINE,
    'description': 'test study', 'seed': 5, 'trials': 6, 'batch': 3, 'sampler': 'nsga2',
    'variables': {'drive.voltage': {'low': 9.0, 'high': 18.0},
                  'linkage.crank_scale': {'low': 0.9, 'high': 1.2}},
    'fixed': {'grasp.timeout': 2.0}, 'family': ['T1'], 'schemes': ['joint_b_fixed'],
    'placements': {'offsets': [0.02, 0.03]}, 'held_out': {'offsets': [0.025]},
    'objectives': ['mean_time', 'envelope_width'],
    'envelope': {'offsets': [0.01, 0.02]}, 'table1': {'parts': ['T1'], 'offset': 0.03},
    # A tuning placement again: the report's robustness rows at no grasp more.
    'robustness': {'offsets': [0.02]}}


def _cli(*args: str, timeout: float = 120.0) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, '-m', 'adaptive_gripper.cli.main', *args], env=ENV,
                          capture_output=True, text=True, timeout=timeout, cwd=ROOT)


def _popen(*args: str) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, '-m', 'adaptive_gripper.cli.main', *args], env=ENV,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=ROOT)


def _wait(condition, timeout: float, what: str) -> None:
    deadline = time.monotonic() + timeout
    while not condition():
        if time.monotonic() > deadline:
            raise AssertionError(f'timed out waiting for {what}')
        time.sleep(0.02)


def _rows(path: Path) -> list[dict]:
    with open(path, newline='') as stream:
        return list(csv.DictReader(stream))


@pytest.fixture(scope='module')
def small_spec(tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp('spec') / 'small.yaml'
    path.write_text(yaml.safe_dump(SMALL))
    return path


@pytest.fixture(scope='module')
def reference(small_spec, tmp_path_factory) -> Path:
    """Run the small study on one worker (in the command's own process); return its folder."""
    out = tmp_path_factory.mktemp('optimize') / 'one'
    done = _cli('optimize', str(small_spec), '--out', str(out), '--workers', '1')
    assert done.returncode == 0, done.stderr
    return out


# --- specifications -----------------------------------------------------------------------------

@pytest.mark.parametrize('spec', SHIPPED, ids=lambda p: p.name)
def test_shipped_specs_load(spec) -> None:
    loaded = optimize_spec.load_spec(spec)
    assert loaded['variables'] and loaded['held_out']
    assert not set(loaded['held_out']) & set(loaded['placements'])


def test_the_full_spec_frees_every_link_the_springs_the_stop_and_the_drive() -> None:
    names = {v.name for v in optimize_spec.load_spec(
        ROOT / 'config' / 'optimize' / 'full.yaml')['variables']}
    # Link 8 as a share of the crank (the parallelogram O-E-F-Q), the other links by length.
    assert set(optimize_spec.LINKS) - {'linkage.link_8'} | {
        optimize_spec.LINK_8_SHARE, 'linkage.crank_scale', 'linkage.stop_x', 'drive.voltage',
        'motor.gear_ratio'} <= names
    assert 'linkage.link_8' not in names
    assert {'sim.linkage.springs.joint_b.stiffness',
            'sim.linkage.springs.joint_f.stiffness'} <= names


def _spec(**changes) -> dict:
    spec = json.loads(json.dumps(SMALL))
    spec.update(changes)
    return spec


@pytest.mark.parametrize('changes, message', [
    ({'variables': {'motor.gear': {'low': 1, 'high': 2}}}, 'variables.motor.gear: unknown motor'),
    ({'variables': {'spring': {'low': 1, 'high': 2}}}, 'variables.spring: unknown parameter'),
    ({'variables': {'drive.voltage': {'low': 12, 'high': 12}}}, 'empty bounds'),
    ({'variables': {'drive.voltage': {'low': 12, 'high': 9}}}, 'empty bounds'),
    ({'variables': {}}, 'at least one variable'),
    ({'variables': {'offset': {'low': 0.01, 'high': 0.02}}}, 'a placement or the part'),
    ({'variables': {'grasp.current_limit': {'low': 1, 'high': 3}}}, 'not part of the design'),
    ({'variables': {'sim.simulation.tilt': {'low': 0.1, 'high': 0.3}}}, 'not part of the design'),
    ({'variables': {'linkage.link_8': {'low': 0.02, 'high': 0.03}}},
     'the linkage assembles for none of 256 designs'),
    ({'variables': {'linkage.link_8': {'low': 0.095, 'high': 0.1},
                    'linkage.link_8_share': {'low': 0.99, 'high': 1.01}}},
     'linkage.link_8_share and linkage.link_8 both set the length of link 8'),
    ({'variables': {'linkage.link_8_share': {'low': 0.99, 'high': 1.01}},
      'fixed': {'linkage.link_8': 0.1}}, 'both set the length of link 8'),
    ({'held_out': {'offsets': [0.02]}}, 'also a tuning placement'),
    ({'objectives': ['speed']}, 'objectives: expected distinct names'),
    ({'sampler': 'tpe'}, 'use nsga2 for several'),
    ({'colour': 'red'}, 'unknown key'),
    ({'family': ['T9']}, 'unknown part preset'),
    ({'batch': 0}, 'batch: expected an integer >= 1'),
    ({'fixed': {'drive.voltage': 12.0}}, 'is also a variable'),
    ({'start_from_shipped': True, 'variables': {'drive.voltage': {'low': 13.0, 'high': 18.0}}},
     'the shipped drive.voltage = 12 is outside its bounds'),
])
def test_bad_specs_are_named(changes, message) -> None:
    with pytest.raises(optimize_spec.OptimizeError, match=message):
        optimize_spec.load_spec(_spec(**changes))


@pytest.mark.parametrize('variables, message', [
    ({'motor.gear': {'low': 1.0, 'high': 2.0}}, 'unknown motor parameter'),
    ({'drive.voltage': {'low': 12.0, 'high': 12.0}}, 'empty bounds'),
    ({'linkage.link_8': {'low': 0.02, 'high': 0.03}}, 'assembles for none'),
])
def test_bad_spec_on_the_command_line_is_one_line_and_status_2(tmp_path, capsys, variables,
                                                               message) -> None:
    spec = tmp_path / 'bad.yaml'
    spec.write_text(yaml.safe_dump(_spec(variables=variables)))
    assert main(['optimize', str(spec), '--out', str(tmp_path / 'run')]) == 2
    err = capsys.readouterr().err
    assert err.count('\n') == 1 and message in err
    assert not (tmp_path / 'run').exists()


# --- designs ------------------------------------------------------------------------------------

def _points(sim: dict) -> dict:
    return {k: np.asarray(v, float) for k, v in sim['linkage']['points'].items()}


def test_the_shipped_linkage_assembles_and_its_values_are_the_configs() -> None:
    base = optimize_spec.load_spec(_spec())['_base']
    setup, problem = optimize_spec.design_setup({}, base)
    assert problem is None and optimize_spec.assembly(setup['sim']) is None
    assert setup['sim'] == json.loads(json.dumps(base))
    values = {name: optimize_spec.shipped_value(name, base) for name in optimize_spec.LINKS}
    assert values['linkage.link_4'] == pytest.approx(0.030)
    assert values['linkage.link_5'] == pytest.approx(0.025)
    assert optimize_spec.shipped_value('drive.voltage', base) == 12.0
    assert optimize_spec.shipped_value('sim.linkage.springs.joint_b.stiffness', base) == 0.5
    # The shipped lengths given as variables rebuild the shipped open pose.
    again, _ = optimize_spec.design_setup(values, base)
    for name, point in _points(again['sim']).items():
        np.testing.assert_allclose(point, _points(base)[name], atol=1e-12)


@pytest.mark.parametrize('name, value', [('linkage.link_4', 0.034), ('linkage.link_5', 0.022),
                                         ('linkage.link_6', 0.028), ('linkage.link_7', 0.027),
                                         ('linkage.link_8', 0.1), ('linkage.link_9', 0.04)])
def test_a_link_length_is_set_and_the_plate_rides_on_link_6(name, value) -> None:
    base = optimize_spec.load_spec(_spec())['_base']
    setup, problem = optimize_spec.design_setup({name: value}, base)
    assert problem is None
    points, old = _points(setup['sim']), _points(base)
    start, end = optimize_spec.LINKS[name]
    assert np.hypot(*(points[end] - points[start])) == pytest.approx(value, abs=1e-12)
    # Every other link keeps its length (H closes links 6 and 7 at theirs).
    for other, (a, b) in optimize_spec.LINKS.items():
        if other != name:
            assert np.hypot(*(points[b] - points[a])) == pytest.approx(
                np.hypot(*(old[b] - old[a])), abs=1e-12), other
    pad, old_pad = (np.asarray(s['linkage']['pad'], float) for s in (setup['sim'], base))
    # Rigidly on link 6: the same distance from G, the same angle to G-H.

    def angle(v):
        return math.atan2(v[1], v[0])
    for k in range(2):
        assert np.hypot(*(pad[k] - points['G'])) == pytest.approx(
            np.hypot(*(old_pad[k] - old['G'])), abs=1e-12)
        assert angle(pad[k] - points['G']) - angle(points['H'] - points['G']) == pytest.approx(
            angle(old_pad[k] - old['G']) - angle(old['H'] - old['G']), abs=1e-9)


@pytest.mark.parametrize('crank, link_5', [(0.85, 0.025), (1.25, 0.025), (0.85, 0.029),
                                           (1.25, 0.021), (1.0, 0.025)])
def test_link_8_as_a_share_of_the_crank_keeps_the_parallelogram(crank, link_5) -> None:
    base = optimize_spec.load_spec(_spec())['_base']
    assert optimize_spec.shipped_value(optimize_spec.LINK_8_SHARE, base) == pytest.approx(1.0)
    values = {'linkage.crank_scale': crank, 'linkage.link_5': link_5}
    setup, problem = optimize_spec.design_setup({**values, optimize_spec.LINK_8_SHARE: 1.0},
                                                base)
    assert problem is None and optimize_spec.assembly(setup['sim']) is None
    p = _points(setup['sim'])
    # O-E-F-Q a parallelogram: QF equal and parallel to OE, OQ to EF.
    np.testing.assert_allclose(p['F'] - p['Q'], p['E'] - p['O'], atol=1e-12)
    np.testing.assert_allclose(p['Q'] - p['O'], p['F'] - p['E'], atol=1e-12)
    assert np.hypot(*(p['E'] - p['O'])) == pytest.approx(crank * 0.0978652, rel=1e-5)
    # A share is of the crank as scaled: 3 % longer than |OE|, whatever the crank.
    longer, _ = optimize_spec.design_setup({**values, optimize_spec.LINK_8_SHARE: 1.03}, base)
    q = _points(longer['sim'])
    assert np.hypot(*(q['F'] - q['Q'])) == pytest.approx(1.03 * np.hypot(*(q['E'] - q['O'])),
                                                         rel=1e-12)
    if crank < 1.0:
        # The shipped |QF| as an absolute length with a shorter crank locks the loop.
        fixed, _ = optimize_spec.design_setup({**values, 'linkage.link_8': 0.0978652}, base)
        assert 'links 5 and 8' in optimize_spec.assembly(fixed['sim'])


def test_the_full_spec_locks_fewer_designs_with_link_8_as_a_share() -> None:
    """Draws within the full spec's bounds: link 8 by share locks fewer than by length."""
    spec = optimize_spec.load_spec(ROOT / 'config' / 'optimize' / 'full.yaml')
    base, rng = spec['_base'], np.random.default_rng(3)

    def locked(variables) -> int:
        count = 0
        for _ in range(40):
            values = {v.name: rng.uniform(v.low, v.high) for v in variables}
            setup, problem = optimize_spec.design_setup(values, base)
            count += problem is not None or optimize_spec.assembly(setup['sim']) is not None
        return count
    by_length = [v if v.name != optimize_spec.LINK_8_SHARE else optimize_spec.Variable(
        'linkage.link_8', 0.094, 0.102) for v in spec['variables']]
    share, length = locked(spec['variables']), locked(by_length)
    assert share < length / 2, (share, length)


def test_stop_position_moves_the_linkage_and_infeasible_designs_say_why() -> None:
    base = optimize_spec.load_spec(_spec())['_base']
    setup, _ = optimize_spec.design_setup({'linkage.stop_x': 0.003}, base)
    for name, point in _points(setup['sim']).items():
        np.testing.assert_allclose(point, _points(base)[name] - [0.003, 0.0], atol=1e-12)
    setup, problem = optimize_spec.design_setup({'linkage.link_8': 0.02}, base)
    assert problem is None
    assert 'links 5 and 8' in optimize_spec.assembly(setup['sim'])
    _, problem = optimize_spec.design_setup({'linkage.link_6': 0.002,
                                             'linkage.link_7': 0.002}, base)
    assert 'links 6 and 7 do not meet' in problem


# --- scoring ------------------------------------------------------------------------------------

def _row(offset: float, success: bool, time_: float = 0.3, on_stop: bool = True,
         code: int = 0) -> dict:
    return {'part': 'T1', 'scheme': 'basic', 'offset': offset, 'success': success,
            'truth_on_stop': on_stop, 'location_time': time_ if success else None,
            'error': '' if success else 'stalled', 'error_code': code, 'message': None}


def test_located_means_the_success_rule_with_the_truth_agreeing() -> None:
    rows = [_row(0.01, True, 0.2), _row(0.02, True, 0.4), _row(0.03, False, code=5),
            _row(0.04, True, 0.1, on_stop=False)]
    result = optimize.evaluate(rows)
    assert (result.grasps, result.located, result.stalled, result.false_successes) == (4, 2, 1, 1)
    assert result.mean_time == pytest.approx(0.3) and result.worst_time == 0.4
    assert len(result.failures) == 2 and 'off S' in result.failures[1]
    assert optimize.envelope_width(rows) == 0.02
    assert optimize.envelope_width([_row(0.01, False)]) == 0.0
    assert math.isnan(optimize.evaluate([_row(0.01, False)]).mean_time)


def test_pareto_front_and_best() -> None:
    def trial(number, values, feasible=True):
        t = optimize.Trial(number, 0, {})
        t.objectives, t.constraints = values, [0.0, 0.0, 0.0 if feasible else 1.0]
        return t
    trials = [trial(0, [0.5, 0.03]), trial(1, [0.4, 0.02]), trial(2, [0.6, 0.02]),
              trial(3, [0.3, 0.04], feasible=False), trial(4, [0.45, 0.03])]
    directions = ['minimize', 'maximize']
    assert [t.number for t in optimize.pareto(trials, directions)] == [1, 4]
    assert optimize.best_trial(trials, directions).number == 1
    assert optimize.best_trial([trials[3]], directions) is None


# --- runs ---------------------------------------------------------------------------------------

@pytest.mark.slow
def test_two_local_workers_give_the_same_trials_and_best_design(reference, small_spec,
                                                                tmp_path) -> None:
    out = tmp_path / 'two'
    done = _cli('optimize', str(small_spec), '--out', str(out), '--workers', '2')
    assert done.returncode == 0, done.stderr
    for name in ('trials.csv', 'best_design.yaml', 'grasps.csv'):
        assert sorted((out / name).read_text().splitlines()) == sorted(
            (reference / name).read_text().splitlines()), name
    assert (out / 'trials.csv').read_bytes() == (reference / 'trials.csv').read_bytes()
    for picture in ('history.png', 'pareto.png'):
        assert (out / picture).read_bytes()[:8] == b'\x89PNG\r\n\x1a\n'
    report = (out / 'report.md').read_text()
    assert 'held-out placements' in report and 'Table I' in report and 'Envelope' in report
    assert '| beyond the envelope (robustness) | best |' in report
    assert 'robustness' in done.stdout
    trials = _rows(out / 'trials.csv')
    assert len(trials) == 6 and [t['generation'] for t in trials] == ['0'] * 3 + ['1'] * 3
    assert 'generation 2/2 told' in done.stderr
    # Another seed draws other designs: equal files above are not equal by construction.
    other = tmp_path / 'other'
    done = _cli('optimize', str(small_spec), '--out', str(other), '--workers', '1', '--seed',
                '6', '--trials', '3')
    assert done.returncode in (0, 1), done.stderr
    assert _rows(other / 'trials.csv')[0]['drive.voltage'] != trials[0]['drive.voltage']


@pytest.mark.slow
def test_best_design_loads_and_grasps_in_simulate(reference, tmp_path) -> None:
    path = reference / 'best_design.yaml'
    design = load_design(path)
    number = int(re.search(r': trial (\d+) ', path.read_text()).group(1))
    trial = _rows(reference / 'trials.csv')[number]
    assert trial['pareto'] == 'true' and trial['feasible'] == 'true'
    assert design['drive']['supply_voltage'] == float(trial['drive.voltage'])
    grasps = {(r['offset'], r['label']): r for r in _rows(reference / 'grasps.csv')}
    expected = grasps[('0.02', f'trial {number}:tuning')]
    done = _cli('simulate', '--part', 'T1', '--scheme', 'joint_b_fixed', '--offset', '0.02',
                '--timeout', '2.0', '--config', FAST_ENGINE, '--design-file', str(path),
                '--json')
    assert done.returncode == 0, done.stderr
    result = json.loads(done.stdout)
    assert result['success'] and result['truth']['on_stop']
    # The same grasp as the trial's: the file is the design the optimiser measured.
    assert result['location_time'] == pytest.approx(float(expected['location_time']), abs=1e-9)
    shipped = _cli('simulate', '--part', 'T1', '--scheme', 'joint_b_fixed', '--offset', '0.02',
                   '--timeout', '2.0', '--config', FAST_ENGINE, '--json')
    assert json.loads(shipped.stdout)['location_time'] != result['location_time']
    # A sweep loads it too, as its design_file.
    spec = tmp_path / 'sweep.yaml'
    spec.write_text(yaml.safe_dump({'design_file': str(path), 'parts': ['T1'],
                                    'schemes': ['joint_b_fixed'], 'offsets': [0.02],
                                    'parameters': {'grasp.timeout': [2.0],
                                                   'grasp.close_voltage': [
                                                       design['drive']['supply_voltage']]}}))
    done = _cli('sweep', str(spec), '--out', str(tmp_path / 'sweep.csv'), '--workers', '1')
    assert done.returncode == 0, done.stderr
    row = _rows(tmp_path / 'sweep.csv')[0]
    assert float(row['location_time']) == pytest.approx(result['location_time'], abs=1e-9)
    broken = tmp_path / 'broken.yaml'
    design.pop('_source')
    broken.write_text(yaml.safe_dump(dict(design, linkage=dict(
        design['linkage'], points=dict(design['linkage']['points'], Q=[-0.02, 0.08])))))
    done = _cli('simulate', '--part', 'T1', '--design-file', str(broken))
    assert done.returncode == 2 and 'does not assemble' in done.stderr, done.stderr
    assert len(done.stderr.strip().splitlines()) == 1


def _grasp_rows(out: Path) -> int:
    path = out / 'grasps.csv'
    return max(0, len(path.read_text().splitlines()) - 1) if path.exists() else 0


def _counts(stdout: str) -> tuple[int, int]:
    """Return (grasps run, grasps from the record) of the command's summary line."""
    words = stdout.split('grasps run, ')[0].split()
    return int(words[-1]), int(stdout.split('grasps run, ')[1].split()[0])


@pytest.mark.slow
def test_a_killed_worker_ends_the_run_and_a_rerun_runs_only_the_missing_grasps(
        reference, small_spec, tmp_path) -> None:
    import psutil
    out = tmp_path / 'killed'
    run = _popen('optimize', str(small_spec), '--out', str(out), '--workers', '2')
    try:
        _wait(lambda: _grasp_rows(out) >= 4 or run.poll() is not None, 60, 'four grasps')
        children = psutil.Process(run.pid).children()
        assert run.poll() is None and children, 'the run ended before a worker was killed'
        children[0].send_signal(signal.SIGKILL)
        _, stderr = run.communicate(timeout=60)
    finally:
        if run.poll() is None:
            run.kill()
    assert run.returncode == 1, stderr
    assert 'a worker process died' in stderr and 'run the same command again' in stderr
    kept = _grasp_rows(out)
    kept_keys = {row['key'] for row in _rows(out / 'grasps.csv')}
    total = len(_rows(reference / 'grasps.csv'))
    assert 4 <= kept < total
    done = _cli('optimize', str(small_spec), '--out', str(out), '--workers', '2')
    assert done.returncode == 0, done.stderr
    ran, loaded = _counts(done.stdout)
    assert loaded == kept and ran + loaded == total
    # The trials the record held whole were taken from it, not run again.
    whole = int(done.stdout.split(' whole from the record')[0].split()[-1])
    by_trial: dict = {}
    for row in _rows(reference / 'grasps.csv'):
        if row['label'].startswith('trial '):
            by_trial.setdefault(row['label'].split(':')[0], set()).add(row['key'])
    assert whole == sum(keys <= kept_keys for keys in by_trial.values()) < 6
    assert (out / 'trials.csv').read_bytes() == (reference / 'trials.csv').read_bytes()
    assert (out / 'best_design.yaml').read_bytes() == (reference / 'best_design.yaml').read_bytes()


@pytest.mark.slow
def test_sigterm_stops_cleanly_and_the_run_resumes(reference, small_spec, tmp_path) -> None:
    out = tmp_path / 'stopped'
    run = _popen('optimize', str(small_spec), '--out', str(out), '--workers', '1')
    try:
        _wait(lambda: _grasp_rows(out) >= 2 or run.poll() is not None, 60, 'two grasps')
        assert run.poll() is None, 'the run ended before the signal'
        run.send_signal(signal.SIGTERM)
        _, stderr = run.communicate(timeout=30)
    finally:
        if run.poll() is None:
            run.kill()
    assert run.returncode == 128 + signal.SIGTERM, stderr
    assert stderr.strip().splitlines()[-1] == 'adaptive-gripper optimize: stopped by SIGTERM'
    assert 'run the same command again to resume' in stderr
    assert 'Traceback' not in stderr
    done = _cli('optimize', str(small_spec), '--out', str(out), '--workers', '1')
    assert done.returncode == 0, done.stderr
    assert (out / 'trials.csv').read_bytes() == (reference / 'trials.csv').read_bytes()


def test_a_folder_of_another_study_is_refused(tmp_path, capsys) -> None:
    spec = tmp_path / 'other.yaml'
    spec.write_text(yaml.safe_dump(_spec()))
    (tmp_path / 'run').mkdir()
    (tmp_path / 'run' / 'study.json').write_text('{"identity": "0123456789abcdef"}')
    # The check runs before any grasp.
    assert main(['optimize', str(spec), '--out', str(tmp_path / 'run'), '--workers', '1']) == 2
    assert 'holds a run of another specification' in capsys.readouterr().err
    assert not (tmp_path / 'run' / 'grasps.csv').exists()


def test_a_record_made_with_another_engine_files_contents_is_refused(tmp_path, capsys) -> None:
    data = yaml.safe_load((ROOT / 'config' / 'sim_adaptive.yaml').read_text())
    engine = tmp_path / 'sim.yaml'
    engine.write_text(yaml.safe_dump(data))
    spec = optimize_spec.load_spec(_spec(config=str(engine)))
    values = {'drive.voltage': 12.0, 'linkage.crank_scale': 1.0}
    setup, _ = optimize_spec.design_setup(values, spec['_base'], spec['fixed'])
    keys = [task['key'] for task in optimize.grasp_tasks(
        spec, values, setup, spec['placements'], spec['family'], spec['schemes'], 'x')]
    optimize.Record(tmp_path / 'run', spec['identity']).close()
    # The same file read again: the same study.
    assert optimize_spec.load_spec(_spec(config=str(engine)))['identity'] == spec['identity']
    data['simulation']['solver_iterations'] += 1
    engine.write_text(yaml.safe_dump(data))
    changed = optimize_spec.load_spec(_spec(config=str(engine)))
    assert changed['identity'] != spec['identity']
    assert not set(keys) & {task['key'] for task in optimize.grasp_tasks(
        changed, values, setup, changed['placements'], changed['family'], changed['schemes'],
        'x')}
    spec_file = tmp_path / 'spec.yaml'
    spec_file.write_text(yaml.safe_dump(_spec(config=str(engine))))
    assert main(['optimize', str(spec_file), '--out', str(tmp_path / 'run'), '--workers',
                 '1']) == 2
    assert 'engine/design settings: use another --out' in capsys.readouterr().err
    assert (tmp_path / 'run' / 'grasps.csv').read_text().count('\n') == 1


@pytest.mark.slow
@pytest.mark.skipif(not DASK.exists(), reason='distributed is not installed')
def test_a_dask_cluster_gives_the_same_best_trial(reference, small_spec, tmp_path) -> None:
    scheduler_file = tmp_path / 'scheduler.json'
    logs = []

    def start(args: list[str], name: str) -> subprocess.Popen:
        logs.append(open(tmp_path / f'{name}.log', 'w'))
        return subprocess.Popen(args, env=ENV, stdout=subprocess.DEVNULL, stderr=logs[-1],
                                cwd=ROOT)

    processes = [start([str(DASK), 'scheduler', '--host', '127.0.0.1', '--port', '0',
                        '--no-dashboard', '--scheduler-file', str(scheduler_file)], 'scheduler')]
    try:
        _wait(lambda: scheduler_file.exists() and scheduler_file.stat().st_size, 30,
              'the scheduler')
        address = json.loads(scheduler_file.read_text())['address']
        for name in ('w1', 'w2'):
            processes.append(start([str(DASK), 'worker', address, '--name', name, '--nthreads',
                                    '1', '--no-nanny', '--no-dashboard', '--host', '127.0.0.1'],
                                   name))
        from distributed import Client
        with Client(address, timeout=10) as client:
            _wait(lambda: len(client.scheduler_info()['workers']) == 2, 30, 'two workers')
            workers = set(client.run(os.getpid).values())
        out = tmp_path / 'dask'
        done = _cli('optimize', str(small_spec), '--out', str(out), '--scheduler', address)
        assert done.returncode == 0, done.stderr
        assert f'on Dask at {address}' in done.stdout
        assert (out / 'trials.csv').read_bytes() == (reference / 'trials.csv').read_bytes()
        assert (out / 'best_design.yaml').read_bytes() == (
            reference / 'best_design.yaml').read_bytes()
        assert workers == {p.pid for p in processes[1:]}
    finally:
        stop_processes(processes)
        for log in logs:
            log.close()
