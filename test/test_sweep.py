"""
Design sweeps: specifications, point keys, the local and the Dask engines, resuming.

The engine tests run ``config/sweeps/rigid_area_small.yaml`` (16 rigid-jaw grasps) through the
command line in fresh processes: on 1 and on 2 local workers, resumed from a partial CSV, and on
a real Dask scheduler with two worker processes on 127.0.0.1, one of which is killed while it
runs a point. Every run must give the same CSV, byte for byte.
"""

import csv
from dataclasses import replace
import json
import os
from pathlib import Path
import signal
import subprocess
import sys
import time

from adaptive_gripper.cli.main import main
from adaptive_gripper.control.grasp import GraspConfig
from adaptive_gripper.experiments import sweep, sweep_spec
from adaptive_gripper.experiments.sweep import point_setup
from adaptive_gripper.experiments.sweep_spec import expand, load_spec, SpecError
from adaptive_gripper.hardware.design import load_config
from adaptive_gripper.plots.sweep import optimum, plot_sweep, read_csv
import numpy as np
import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]
SMALL = ROOT / 'config' / 'sweeps' / 'rigid_area_small.yaml'
SHIPPED = sorted((ROOT / 'config' / 'sweeps').glob('*.yaml'))
ENV = dict(os.environ, PYTHONPATH=os.pathsep.join(
    [str(ROOT)] + [p for p in os.environ.get('PYTHONPATH', '').split(os.pathsep) if p]))
DASK = Path(sys.executable).with_name('dask')


def _sweep_cli(*args: str, timeout: float = 120.0) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, '-m', 'adaptive_gripper.cli.main', 'sweep', *args],
                          env=ENV, capture_output=True, text=True, timeout=timeout, cwd=ROOT)


@pytest.fixture(scope='module')
def reference(tmp_path_factory) -> Path:
    """Run the small spec on one worker (in the sweep's own process); return its CSV."""
    out = tmp_path_factory.mktemp('sweep') / 'one.csv'
    done = _sweep_cli(str(SMALL), '--out', str(out), '--workers', '1')
    assert done.returncode == 0, done.stderr
    return out


def _keys(path: Path) -> list[str]:
    with open(path, newline='') as stream:
        return [row['key'] for row in csv.DictReader(stream)]


# --- specifications -----------------------------------------------------------------------------

@pytest.mark.parametrize('spec', SHIPPED, ids=lambda p: p.name)
def test_shipped_specs_load(spec) -> None:
    loaded = load_spec(spec)
    points = expand(loaded)
    assert len({p['key'] for p in points}) == len(points)
    assert [p['index'] for p in points] == list(range(len(points)))


def test_rigid_area_spec_is_the_validation_grid() -> None:
    points = expand(load_spec(ROOT / 'config' / 'sweeps' / 'rigid_area.yaml'))
    assert len(points) == 21 * 24
    radii = sorted({p['parameters']['part.radius'] for p in points})
    gaps = sorted({p['offset'] for p in points})
    np.testing.assert_allclose(radii, np.arange(2, 23) * 1e-3)
    np.testing.assert_allclose(gaps, np.arange(0, 116, 5) * 1e-3)
    # Radius-major, as the validation's columns.
    assert points[1]['parameters']['part.radius'] == points[0]['parameters']['part.radius']
    assert points[1]['offset'] > points[0]['offset']


def _spec(**changes) -> dict:
    base = {'design': 'adaptive', 'parts': ['T1', 'C'], 'schemes': ['basic', 'joint_b_fixed'],
            'offsets': [0.02, 0.03], 'parameters': {'drive.voltage': [9.0, 12.0]}}
    base.update(changes)
    return base


@pytest.mark.parametrize('changes, message', [
    ({'design': 'hydraulic'}, 'design: expected adaptive or rigid'),
    ({'colour': 'red'}, 'unknown key'),
    ({'schemes': ['fast']}, 'unknown scheme'),
    ({'parameters': {'motor.gear': [1.0]}}, 'unknown motor parameter'),
    ({'parameters': {'sim.linkage.points.Z': [1.0]}}, 'has no linkage.points.Z'),
    ({'parameters': {'sim.linkage': [1.0]}}, 'names a section'),
    ({'parameters': {'spring': [1.0]}}, 'unknown parameter'),
    ({'parameters': {'drive.voltage': {'low': 9.0, 'high': 12.0}}}, 'needs samples'),
    ({'parameters': {'drive.voltage': {'low': 12.0, 'high': 9.0}}, 'samples': 2}, 'low < high'),
    ({'parameters': {'drive.voltage': {'first': 9, 'last': 6, 'step': 1}}}, 'first <= last'),
    ({'parameters': {'drive.voltage': ['high']}}, 'expected a number'),
    ({'offsets': [0.03, 0.03]}, 'same grasp'),
    ({'parts': ['T9']}, 'unknown part preset'),
    ({'design': 'rigid', 'schemes': ['joint_b_fixed']}, 'basic scheme only'),
    ({'design': 'rigid', 'parts': [{'shape': 'cylinder', 'radius': 0.01}],
      'schemes': ['basic'], 'parameters': {'linkage.crank_scale': [1.0]}}, 'only the adaptive'),
    ({'samples': 3}, 'no parameter has a random'),
])
def test_bad_specs_are_named(changes, message) -> None:
    with pytest.raises(SpecError, match=message):
        load_spec(_spec(**changes))


def test_bad_spec_on_the_command_line_is_one_line_and_status_2(tmp_path, capsys) -> None:
    spec = tmp_path / 'bad.yaml'
    spec.write_text('design: adaptive\nparameters:\n  motor.gear: [1.0]\n')
    assert main(['sweep', str(spec), '--out', str(tmp_path / 'x.csv')]) == 2
    err = capsys.readouterr().err
    assert err.count('\n') == 1 and 'unknown motor parameter' in err
    assert not (tmp_path / 'x.csv').exists()


def test_a_huge_grid_is_refused_by_its_count_before_any_point_is_made() -> None:
    spec = _spec(parameters={'drive.voltage': {'first': 1, 'last': 100, 'step': 1},
                             'motor.gear_ratio': {'first': 1, 'last': 100, 'step': 1},
                             'grasp.timeout': {'first': 1, 'last': 1001, 'step': 1}})
    # 100 * 100 * 1001 values * 2 parts * 2 schemes * 2 offsets: the exact count is named
    with pytest.raises(SpecError, match='80080000 points, more than the 1000000'):
        load_spec(spec)


@pytest.mark.parametrize('parameter, values, message', [
    ('grasp.timeout', [0.0, 5.0], 'grasp parameter timeout must be positive'),
    ('driver.control_rate', [0.0], 'control_rate must be positive'),
    ('motor.gear_ratio', [0.0], 'motor parameter gear_ratio must be positive'),
])
def test_points_the_simulation_cannot_run_are_refused_before_any_runs(
        tmp_path, capsys, parameter, values, message) -> None:
    spec = tmp_path / 'spec.yaml'
    spec.write_text(json.dumps(_spec(parameters={parameter: values})))
    out = tmp_path / 'x.csv'
    assert main(['sweep', str(spec), '--out', str(out), '--workers', '1']) == 2
    err = capsys.readouterr().err
    assert err.count('\n') == 1 and message in err and 'point 0 (T1' in err, err
    assert not out.exists()


def test_a_plot_into_a_missing_folder_is_refused_before_any_point_runs(tmp_path, capsys) -> None:
    out = tmp_path / 'x.csv'
    assert main(['sweep', str(SMALL), '--out', str(out), '--plot',
                 str(tmp_path / 'absent' / 'map.png')]) == 2
    err = capsys.readouterr().err
    assert err.count('\n') == 1 and 'no folder' in err
    assert not out.exists()


def test_local_workers_are_no_more_than_the_points(tmp_path) -> None:
    spec = load_spec(_spec(parts=['T1'], schemes=['basic'], offsets=[0.03],
                           parameters={'drive.voltage': [9.0, 12.0]}))
    work = sweep.tasks(spec, expand(spec))
    import multiprocessing
    alive = []

    def collect(row: dict) -> None:
        alive.append(len(multiprocessing.active_children()))
    sweep.run_local(work, 16, collect)
    assert len(alive) == 2 and max(alive) <= 2, alive


class _FakeScheduler:
    """A TCP server that accepts and then says nothing, or answers HTTP 400."""

    def __init__(self, answer: bytes = b'') -> None:
        import socket
        import threading
        self._server = socket.create_server(('127.0.0.1', 0))
        self.address = f'tcp://127.0.0.1:{self._server.getsockname()[1]}'
        self._answer = answer
        self._connections: list = []
        threading.Thread(target=self._serve, daemon=True).start()

    def _serve(self) -> None:
        while True:
            try:
                connection, _ = self._server.accept()
            except OSError:
                return
            self._connections.append(connection)
            if self._answer:
                connection.recv(4096)
                connection.sendall(self._answer)

    def close(self) -> None:
        for connection in self._connections:
            connection.close()
        self._server.close()


@pytest.mark.skipif(not DASK.exists(), reason='distributed is not installed')
def test_a_scheduler_that_never_answers_is_given_up_in_bounded_time() -> None:
    silent = _FakeScheduler()
    try:
        with pytest.raises(SpecError, match='did not answer within 0.5 s'):
            sweep.probe_scheduler(silent.address, timeout=0.5)
    finally:
        silent.close()


@pytest.mark.skipif(not DASK.exists(), reason='distributed is not installed')
def test_a_server_that_answers_http_is_one_line_and_nothing_runs(tmp_path, capsys) -> None:
    http = _FakeScheduler(b'HTTP/1.1 400 Bad Request\r\nContent-Length: 0\r\n\r\n')
    out = tmp_path / 'x.csv'
    try:
        assert main(['sweep', str(SMALL), '--out', str(out), '--scheduler', http.address]) == 2
    finally:
        http.close()
    err = capsys.readouterr().err
    assert err.count('\n') == 1 and f'cannot reach a Dask scheduler at {http.address}' in err
    assert not out.exists()


def test_points_order_and_keys() -> None:
    points = expand(load_spec(_spec()))
    assert len(points) == 2 * 2 * 2 * 2
    # Innermost the offset, then the scheme, the part, and outermost the parameter.
    assert [p['offset'] for p in points[:2]] == [0.02, 0.03]
    assert points[0]['parameters'] == {'drive.voltage': 9.0}
    assert points[-1]['parameters'] == {'drive.voltage': 12.0}
    again = expand(load_spec(_spec(parameters={'drive.voltage': [12.0, 9.0]})))
    # A point's key is its inputs, not its place in the sweep.
    assert {p['key']: p['part_name'] for p in points} == {
        p['key']: p['part_name'] for p in again}
    assert points[0]['index'] == 0 and again[0]['key'] != points[0]['key']


def test_random_draws_come_from_the_seed_and_the_sample() -> None:
    spec = _spec(samples=3, parameters={'drive.voltage': {'low': 6.0, 'high': 18.0},
                                        'linkage.crank_scale': [0.9, 1.1]})
    first = expand(load_spec(spec))
    second = expand(load_spec(spec))
    other = expand(load_spec(dict(spec, seed=1)))
    voltages = [p['parameters']['drive.voltage'] for p in first]
    assert voltages == [p['parameters']['drive.voltage'] for p in second]
    assert voltages != [p['parameters']['drive.voltage'] for p in other]
    assert all(6.0 <= v < 18.0 for v in voltages)
    # One draw per sample: every grid point, part and scheme of a sample sees the same value.
    per_sample = len(first) // 3
    assert len(set(voltages[:per_sample])) == 1 and len(set(voltages)) == 3
    # A sample's draw is its own: a longer sweep of the same seed begins with the same draws
    # (so a sweep can be extended, and a resumed one draws what the first run drew).
    longer = expand(load_spec(dict(spec, samples=5)))
    assert [p['parameters']['drive.voltage'] for p in longer][:len(voltages)] == voltages


def test_setup_sets_each_namespace() -> None:
    spec = load_spec(_spec(parameters={
        'sim.linkage.springs.joint_b.stiffness': [0.8], 'motor.gear_ratio': [500.0],
        'grasp.current_limit': [1.5], 'driver.control_rate': [200.0], 'drive.voltage': [9.0],
        'sim.simulation.solver_iterations': [80.0]}))
    setup = point_setup(expand(spec)[0], spec['_base'])
    assert setup['sim']['linkage']['springs']['joint_b']['stiffness'] == 0.8
    assert setup['sim']['simulation']['solver_iterations'] == 80
    assert isinstance(setup['sim']['simulation']['solver_iterations'], int)
    assert setup['motor']['gear_ratio'] == 500.0 and setup['motor']['supply_voltage'] == 9.0
    assert setup['grasp'] == {'current_limit': 1.5, 'close_voltage': 9.0}
    assert setup['driver'] == {'control_rate': 200.0}
    # The base configuration is not touched.
    assert spec['_base']['linkage']['springs']['joint_b']['stiffness'] == 0.5


def test_a_count_among_the_grasp_parameters_is_a_whole_number() -> None:
    spec = load_spec(_spec(parameters={'grasp.relocate_limit': [1.0, 2.5]}))
    setups = [point_setup(point, spec['_base']) for point in expand(spec)]
    first, second = (next(setup for setup in setups if setup['grasp']['relocate_limit'] == value)
                     for value in (1, 2.5))
    assert first['grasp'] == {'relocate_limit': 1}
    config = replace(GraspConfig(), **first['grasp'])
    assert config.relocate_limit == 1
    with pytest.raises(ValueError, match='relocate_limit must be a count'):
        replace(GraspConfig(), **second['grasp'])


@pytest.mark.parametrize('scale', [0.8, 1.25])
def test_crank_scale_moves_the_frame_pivots_only(scale) -> None:
    spec = load_spec(_spec(parameters={'linkage.crank_scale': [scale]}))
    base = {k: np.array(v) for k, v in spec['_base']['linkage']['points'].items()}
    moved = {k: np.array(v) for k, v in point_setup(
        expand(spec)[0], spec['_base'])['sim']['linkage']['points'].items()}
    assert np.linalg.norm(moved['E'] - moved['O']) == pytest.approx(
        scale * np.linalg.norm(base['E'] - base['O']))
    # O-E-F-Q stays a parallelogram; the contour and the plate stay in place.
    np.testing.assert_allclose(moved['E'] - moved['O'], moved['F'] - moved['Q'], atol=1e-12)
    for name in 'BEFGH':
        np.testing.assert_array_equal(moved[name], base[name])


def _engine_copy(folder: Path, name: str = 'sim.yaml', **simulation) -> Path:
    """Write the packaged rigid engine file with ``simulation`` values changed; return it."""
    data = yaml.safe_load((ROOT / 'config' / 'sim_rigid.yaml').read_text())
    data['simulation'].update(simulation)
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / name
    path.write_text(yaml.safe_dump(data))
    return path


def test_keys_hold_the_settings_loaded_not_where_they_are_read() -> None:
    spec = {'design': 'rigid', 'parts': [{'shape': 'cylinder', 'radius': 0.01, 'length': 0.038}],
            'offsets': [0.02]}
    packaged = expand(load_spec(spec))[0]
    # The packaged engine file named, as a path: another name, the same settings.
    named = expand(load_spec(dict(spec, config=str(ROOT / 'config' / 'sim_rigid.yaml'))))[0]
    assert named['settings'] == packaged['settings'] and named['key'] != packaged['key']
    for tweak in ({'settle_time': 0.2}, {'solver_iterations': 61}):
        changed = sweep_spec.settings_digest(load_config(None, 'rigid') | {
            'simulation': {**load_config(None, 'rigid')['simulation'], **tweak}})
        assert changed != packaged['settings']


def test_a_design_files_contents_are_in_the_key(tmp_path) -> None:
    data = yaml.safe_load((ROOT / 'config' / 'design' / 'rigid.yaml').read_text())
    design = tmp_path / 'rigid.yaml'
    design.write_text(yaml.safe_dump(data))
    spec = {'design': 'rigid', 'design_file': str(design), 'offsets': [0.02],
            'parts': [{'shape': 'cylinder', 'radius': 0.01, 'length': 0.038}]}
    before = expand(load_spec(spec))[0]
    data['friction'] = {key: value * 1.5 for key, value in data['friction'].items()}
    design.write_text(yaml.safe_dump(data))
    after = expand(load_spec(spec))[0]
    assert after['settings'] != before['settings'] and after['key'] != before['key']


@pytest.mark.slow
def test_rows_of_another_engine_files_contents_run_again(tmp_path, capsys) -> None:
    engine = _engine_copy(tmp_path / 'engine')
    spec = {'design': 'rigid', 'config': str(engine), 'parameters': {'grasp.timeout': [1.5]},
            'parts': [{'shape': 'cylinder', 'radius': 0.012, 'length': 0.038}],
            'offsets': [0.0, 0.04]}
    out = tmp_path / 'sweep.csv'

    def resume() -> list:
        ran: list = []
        sweep.run_sweep(load_spec(spec), out, workers=1, progress=lambda *args: ran.append(args))
        return ran

    assert len(resume()) == 2
    first = out.read_bytes()
    capsys.readouterr()
    # The same settings: nothing to run, the file as it was, nothing said.
    assert resume() == [] and out.read_bytes() == first
    assert capsys.readouterr().err == ''
    # One setting of the same file changed: both points run again, and the resume says why.
    _engine_copy(tmp_path / 'engine', settle_time=0.2)
    assert len(resume()) == 2
    assert (f'2 rows of {out} were made with other engine/design settings: not reused'
            in capsys.readouterr().err)
    assert set(_keys(out)).isdisjoint(row['key'] for row in csv.DictReader(
        first.decode().splitlines()))
    assert len(_keys(out)) == 2 and resume() == []


# --- engines ------------------------------------------------------------------------------------

@pytest.mark.slow
def test_two_local_workers_give_the_same_csv(reference, tmp_path) -> None:
    out = tmp_path / 'two.csv'
    done = _sweep_cli(str(SMALL), '--out', str(out), '--workers', '2', '--plot',
                      str(tmp_path / 'small.png'))
    assert done.returncode == 0, done.stderr
    assert out.read_bytes() == reference.read_bytes()
    assert 'sweep: 16/16 points' in done.stderr
    assert (tmp_path / 'small.png').read_bytes()[:8] == b'\x89PNG\r\n\x1a\n'
    rows = read_csv(reference)
    assert len(rows) == 16 and len({row['key'] for row in rows}) == 16
    # Both outcomes occur: a test of equal files that only ever saw one outcome proves less.
    assert {row['success'] for row in rows} == {True, False}
    for row in rows:
        assert row['part'] == 'cylinder'
        assert (row['location_time'] is not None) == row['success']
        assert row['error'] is None if row['success'] else row['error']
        # A cylinder located on the stop keeps one free motion, its own spin: rank 5. Short of
        # the stop it lacks the stop's support too: rank 4 or less.
        assert row['final_rank'] == 5 if row['success'] else row['final_rank'] <= 4


@pytest.mark.slow
def test_a_rerun_skips_finished_points(reference, tmp_path) -> None:
    out = tmp_path / 'partial.csv'
    lines = reference.read_text().splitlines(keepends=True)
    # Header, five finished points out of order and a line cut off by an interrupted run.
    out.write_text(''.join([lines[0]] + lines[9:12] + lines[2:4] + [lines[5][:20]]))
    done = _sweep_cli(str(SMALL), '--out', str(out), '--workers', '1')
    assert done.returncode == 0, done.stderr
    assert out.read_bytes() == reference.read_bytes()
    assert 'sweep: 6/16 points' in done.stderr.splitlines()[0]


@pytest.mark.slow
def test_resume_refuses_another_specs_csv(reference, tmp_path) -> None:
    out = tmp_path / 'other.csv'
    out.write_text('key,index,design\n')
    done = _sweep_cli(str(SMALL), '--out', str(out))
    assert done.returncode == 2
    assert "columns are not this specification's" in done.stderr
    assert len(done.stderr.strip().splitlines()) == 1


def _start(args: list[str], log: Path) -> subprocess.Popen:
    return subprocess.Popen(args, env=ENV, stdout=subprocess.DEVNULL,
                            stderr=open(log, 'w'), cwd=ROOT)


def _wait(condition, timeout: float, what: str) -> None:
    deadline = time.monotonic() + timeout
    while not condition():
        if time.monotonic() > deadline:
            raise AssertionError(f'timed out waiting for {what}')
        time.sleep(0.05)


@pytest.mark.slow
@pytest.mark.skipif(not DASK.exists(), reason='distributed is not installed')
def test_dask_cluster_gives_the_same_csv_and_survives_a_lost_worker(reference,
                                                                    tmp_path) -> None:
    from distributed import Client
    scheduler_file = tmp_path / 'scheduler.json'
    processes = [_start([str(DASK), 'scheduler', '--host', '127.0.0.1', '--port', '0',
                         '--no-dashboard', '--scheduler-file', str(scheduler_file)],
                        tmp_path / 'scheduler.log')]
    try:
        _wait(lambda: scheduler_file.exists() and scheduler_file.stat().st_size, 30,
              'the scheduler')
        address = json.loads(scheduler_file.read_text())['address']
        assert address.startswith('tcp://127.0.0.1:')
        workers = {}
        for name in ('w1', 'w2'):
            worker = _start([str(DASK), 'worker', address, '--name', name, '--nthreads', '1',
                             '--no-nanny', '--no-dashboard', '--host', '127.0.0.1'],
                            tmp_path / f'{name}.log')
            processes.append(worker)
            workers[worker.pid] = worker
        with Client(address, timeout=10) as client:
            _wait(lambda: len(client.scheduler_info()['workers']) == 2, 30, 'two workers')
            pids = client.run(os.getpid)
            assert set(pids.values()) == set(workers)
            out = tmp_path / 'dask.csv'
            run = subprocess.Popen([sys.executable, '-m', 'adaptive_gripper.cli.main', 'sweep',
                                    str(SMALL), '--out', str(out), '--scheduler', address],
                                   env=ENV, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                   text=True, cwd=ROOT)
            processes.append(run)

            def frozen_busy_worker():
                """
                Freeze a worker that runs points, after the first rows; return (pid, keys).

                Stopped (SIGSTOP), it can finish nothing more: the points it holds are lost
                when it is killed, however fast the others are.
                """
                if not out.exists() or len(out.read_text().splitlines()) < 3:
                    return None
                for worker_address, keys in client.processing().items():
                    if keys and worker_address in pids:
                        pid = pids[worker_address]
                        workers[pid].send_signal(signal.SIGSTOP)
                        held = client.processing().get(worker_address)
                        if held:
                            return pid, list(held)
                        workers[pid].send_signal(signal.SIGCONT)
                return None

            found = []
            _wait(lambda: found.append(frozen_busy_worker()) or found[-1], 60, 'a busy worker')
            pid, lost_keys = found[-1]
            workers[pid].send_signal(signal.SIGKILL)
            workers[pid].wait(10)
            rows_at_kill = len(out.read_text().splitlines()) - 1
            stdout, stderr = run.communicate(timeout=90)
        assert run.returncode == 0, stderr
        assert rows_at_kill < 16, 'the sweep ended before the worker was killed'
        assert out.read_bytes() == reference.read_bytes()
        keys = _keys(out)
        assert len(keys) == len(set(keys)) == 16
        # The points the killed worker was running were rerun and are there once each.
        for key in lost_keys:
            assert key.removeprefix('sweep-point-') in keys
        assert 'on Dask at' in stdout
    finally:
        stop_processes(processes)


def stop_processes(processes: list, grace: float = 10.0) -> None:
    """Stop child processes, last started first: SIGTERM, then SIGKILL after ``grace`` s."""
    for process in reversed(processes):
        if process.poll() is None:
            process.send_signal(signal.SIGTERM)
            try:
                process.wait(grace)
            except subprocess.TimeoutExpired:
                process.kill()
                process.wait(5)


# --- pictures -----------------------------------------------------------------------------------

def test_heat_map_and_optimum(tmp_path) -> None:
    rows = []
    for part in ('T1', 'C'):
        for scheme in ('basic', 'joint_b_fixed'):
            for x in (0.8, 1.0, 1.25):
                for y in (6.0, 12.0):
                    located = not (x == 0.8 and y == 6.0 and part == 'C')
                    time_ = 1.0 / (x * y) + (0.1 if scheme == 'basic' else 0.0)
                    rows.append({'part': part, 'scheme': scheme, 'crank': x, 'volts': y,
                                 'success': located,
                                 'location_time': time_ if located else None})
    best = optimum(rows, 'crank', 'volts')
    assert (best.x, best.y, best.points, best.located) == (1.25, 12.0, 4, 4)
    assert best.mean_time == pytest.approx(1 / 15 + 0.05)
    for metric in ('location_time', 'success'):
        png = plot_sweep(rows, tmp_path / f'{metric}.png', 'crank', 'volts', metric,
                         baseline=(1.0, 12.0))
        assert png.read_bytes()[:8] == b'\x89PNG\r\n\x1a\n'
    with pytest.raises(ValueError, match='not a column'):
        plot_sweep(rows, tmp_path / 'x.png', 'crank', 'amps')
