"""
Design sweeps: many simulated grasps over design, motor, grasp and placement parameters.

The points come from a specification (:mod:`adaptive_gripper.experiments.sweep_spec`: the format
and the parameter names). :func:`run_point` runs one point (in any process: it builds or reuses a
simulation of its own); :func:`run_sweep` runs the points that the output CSV does not hold yet on
a local process pool or a Dask cluster and writes one row per grasp, sorted by the point's index.
"""

import csv
from dataclasses import replace
import json
import os
from pathlib import Path
import signal
import sys
import threading
import time
from typing import Any, Callable, Iterable, Optional

from adaptive_gripper.control.grasp import GraspConfig
from adaptive_gripper.experiments.sweep_spec import (columns, expand, part_args, path_in,
                                                     point_key, RESULT_COLUMNS, SpecError,
                                                     STOP_STEP_COLUMNS)
from adaptive_gripper.hardware.motor import MotorParams
from adaptive_gripper.parts import make_part
from adaptive_gripper.signals import check_stop, die_with_parent, polling
import numpy as np


#: Times in the rows are rounded to this many decimals of a second (see :func:`_rounded`).
TIME_DIGITS = 9


def point_setup(point: dict, base: dict) -> dict:
    """
    Resolve a point into what a simulation needs (JSON-ready).

    :param point: a point from :func:`expand`
    :param base: the base simulation configuration (as :func:`load_config` returns it)
    :return: ``sim`` (the configuration dict), ``motor`` (MotorParams fields), ``driver``
        (DriverSettings overrides), ``grasp`` (GraspConfig overrides)
    """
    sim = json.loads(json.dumps(base))
    motor = {key: float(value) for key, value in base['drive'].items()}
    driver: dict[str, float] = {}
    grasp: dict[str, float] = {}
    preload = None
    for name, value in point['parameters'].items():
        space, _, rest = name.partition('.')
        if space == 'sim':
            container, key = path_in(sim, rest.split('.'), name)
            container[key] = type(container[key])(value) if isinstance(
                container[key], int) and not isinstance(container[key], bool) else value
        elif space == 'motor':
            motor[rest] = value
        elif space == 'driver':
            driver[rest] = value
        elif space == 'grasp':
            # a spec's numbers are floats; a count (relocate_limit) takes a whole one as an int
            counted = isinstance(getattr(GraspConfig, rest, None), int)
            grasp[rest] = int(value) if counted and float(value).is_integer() else value
        elif name == 'drive.voltage':
            motor['supply_voltage'] = value
            grasp['close_voltage'] = value
        elif name == 'linkage.crank_scale':
            _scale_crank(sim, value)
        elif name == 'linkage.b_preload':
            preload = value
    if preload is not None:
        _preload_joint_b(sim, preload)
    return {'sim': sim, 'motor': motor, 'driver': driver, 'grasp': grasp}


def _preload_joint_b(sim: dict, preload: float) -> None:
    """
    Set joint B's rest angle for a spring torque ``preload`` (N m) toward its upper stop there.

    Negative: the spring pulls the group off the stop (the shipped 0.5 N m/rad resting at 0
    rad, 0.05 rad below the stop: -0.025 N m; the group's weight holds it near the stop).
    """
    spring = sim['linkage']['springs']['joint_b']
    stiffness = float(spring['stiffness'])
    if not stiffness > 0:
        raise ValueError(f'linkage.b_preload needs a spring of positive stiffness, got '
                         f'{stiffness} N m/rad')
    spring['rest'] = float(spring['range'][1]) + preload / stiffness


def _scale_crank(sim: dict, scale: float) -> None:
    """Move O and Q along E-O so that |OE| becomes ``scale`` times its configured length."""
    if not scale > 0:
        raise ValueError(f'linkage.crank_scale must be positive, got {scale}')
    points = sim['linkage']['points']
    e, o = np.asarray(points['E'], float), np.asarray(points['O'], float)
    shift = (scale - 1.0) * (o - e)
    for name in ('O', 'Q'):
        points[name] = [float(v) for v in np.asarray(points[name], float) + shift]


_local = threading.local()


def _simulation(design: str, sim: dict, motor: dict) -> Any:
    """Return this thread's simulation of (design, configuration, motor), building it once."""
    from adaptive_gripper.sim.backend import create_simulation
    tag = point_key({'design': design, 'sim': sim, 'motor': motor})
    cached = getattr(_local, 'simulation', None)
    if cached is not None and cached[0] == tag:
        return cached[1]
    if cached is not None:
        cached[1].close()
        _local.simulation = None
    gripper = create_simulation(design, sim, MotorParams(**motor))
    _local.simulation = (tag, gripper)
    return gripper


def _rounded(seconds: 'float | None') -> 'float | None':
    """
    Round a time to 1 ns.

    Times are differences of the simulation clock, which runs on across the grasps of one
    simulation: the same grasp gives the same steps but, after another history, differs in the
    last bits of the difference (1e-15 s). The step is 1 ms, so 1 ns loses nothing.
    """
    return None if seconds is None else round(float(seconds), TIME_DIGITS)


def run_point(task: dict, gripper: Any = None) -> dict:
    """
    Run one point's grasp; return its CSV row (without timing: rows are deterministic).

    The simulation is built in this process (or reused from the previous point of the same
    configuration: spawning the part resets the scene), so the result does not depend on the
    worker that runs it.

    :param task: a point of :func:`expand` with ``setup`` from :func:`point_setup`
    :param gripper: a simulation of the task's configuration to run on (None: this thread's)
    :return: the row: the point's inputs, ``success``, ``error`` ('' on success),
        ``error_code``, ``location_time`` (s, None on failure), ``sim_time`` (s), ``final_rank``
        (the last locating snapshot's rank, None if none), ``final_stage`` (the stage the grasp
        answered with), ``relocations`` (the drive closed again after the part left S), the
        simulator's truth at the answer ``truth_on_stop`` and ``truth_gap`` (m; for validation, see
        :class:`~adaptive_gripper.experiments.run.GraspRun`), and, not in the CSV, ``wall_time``
        and ``cpu_time`` (s)
    """
    from adaptive_gripper.experiments.run import driver_settings, run_grasp
    setup = task['setup']
    wall, cpu = time.perf_counter(), time.process_time()
    row = {name: task[name] for name in ('key', 'index', 'design', 'scheme', 'offset', 'yaw')}
    row['part'] = task['part_name']
    row.update(task['parameters'])
    last: dict[str, Any] = {}
    measured = task.get('measure', [])
    trace: list[tuple[float, float, bool]] = []

    def keep_rank(_wall: float, state: Any, snapshot: Any) -> None:
        last['rank'] = int(snapshot.rank)
        if measured:
            # The simulator's truth, for the measure only: no source reads it.
            touching = last['gripper'].probe.stop_truth()[0]
            trace.append((state.stamp, state.motor.current, bool(touching)))

    try:
        settings = replace(driver_settings(), **setup['driver'])
        part = make_part(**part_args(task['part'], task['parameters']))
        gripper = gripper or _simulation(task['design'], setup['sim'], setup['motor'])
        config = replace(settings.grasp_config(gripper.capabilities.supply_voltage),
                         **setup['grasp'])
        last['gripper'] = gripper
        run = run_grasp(gripper, part, task['scheme'], task['offset'], task['yaw'],
                        config=config, settings=settings, on_progress=keep_rank,
                        source=task.get('source', 'contacts'))
        row.update(success=bool(run.success), error=run.error, error_code=int(run.error_code),
                   location_time=_rounded(run.location_time), sim_time=_rounded(run.sim_time),
                   final_stage=run.final_state['stage'], relocations=run.relocations,
                   truth_on_stop=bool(run.truth['on_stop']),
                   truth_gap=round(float(run.truth['distance_to_stop']), 6))
    except ValueError as exc:
        # A goal or design the simulation refuses: a result of the sweep, not a crash.
        row.update(success=False, error='invalid', error_code=1, location_time=None,
                   sim_time=0.0, message=' '.join(str(exc).split()))
    row['final_rank'] = last.get('rank')
    if 'stop_step' in measured:
        row.update(zip(STOP_STEP_COLUMNS, stop_step(trace)))
    row['wall_time'] = time.perf_counter() - wall
    row['cpu_time'] = time.process_time() - cpu
    return row


def stop_step(trace: list[tuple[float, float, bool]]) -> tuple['float | None', 'float | None']:
    """
    Return the drive current's change where the part reaches S, and the ripple before it (A).

    :param trace: (time s, motor current A, the part touches S by the simulator's truth) of
        every control sample of a grasp
    :return: (the mean current from 10 to 40 ms after the part first touches S less the mean
        over the 90 ms before it that end 10 ms before, the standard deviation over those
        90 ms); (None, None) when the part never touches S or the grasp ended before 40 ms
    """
    touch = next((t for t, _, on in trace if on), None)
    if touch is None or trace[-1][0] < touch + 0.04 - 1e-9:
        return None, None
    before = [i for t, i, _ in trace if touch - 0.1 - 1e-9 <= t <= touch - 0.01 + 1e-9]
    after = [i for t, i, _ in trace if touch + 0.01 - 1e-9 <= t <= touch + 0.04 + 1e-9]
    if not before or not after:
        return None, None
    level = float(np.mean(before))
    return round(float(np.mean(after)) - level, 6), round(float(np.std(before)), 6)


def tasks(spec: dict, points: Iterable[dict]) -> list[dict]:
    """Return the points with their resolved ``setup`` (see :func:`point_setup`)."""
    return [dict(point, setup=point_setup(point, spec['_base']),
                 source=spec.get('source', 'contacts'), measure=spec.get('measure', []))
            for point in points]


def check_tasks(work: list[dict]) -> None:
    """
    Refuse, before any grasp runs, a task whose setup the simulation cannot take.

    The driver's settings, the grasp's configuration, the motor, the design model (from its
    configuration, without the physics engine) and the part are built as :func:`run_point`
    builds them; each distinct setup once.

    :raises SpecError: naming the first point at fault and the reason
    """
    from adaptive_gripper.sim.model import build_model
    from adaptive_gripper.experiments.run import driver_settings
    base = driver_settings()
    seen: set = set()
    for task in work:
        setup = task['setup']
        key = point_key({'design': task['design'], 'setup': setup, 'part': task['part'],
                         'parameters': task['parameters']})
        if key in seen:
            continue
        seen.add(key)
        try:
            settings = replace(base, **setup['driver'])
            motor = MotorParams(**setup['motor'])
            replace(settings.grasp_config(motor.supply_voltage), **setup['grasp'])
            build_model(setup['sim'], task['design'])
            make_part(**part_args(task['part'], task['parameters']))
        except (TypeError, ValueError) as exc:
            raise SpecError(f'point {task["index"]} ({task["part_name"]}, '
                            f'{_values_text(task["parameters"])}): '
                            f'{" ".join(str(exc).split())}') from None


def _values_text(parameters: dict) -> str:
    return ', '.join(f'{name} = {value:g}' for name, value in parameters.items()) or 'defaults'


# --- CSV ----------------------------------------------------------------------------------------

def _inputs_text(point: dict, names: list[str]) -> tuple:
    """Return a point's input columns (all but the key) as its CSV row writes them."""
    values = dict(point['parameters'], index=point['index'], design=point['design'],
                  part=point['part_name'], scheme=point['scheme'], offset=point['offset'],
                  yaw=point['yaw'])
    return tuple(csv_cell(values[name]) for name in names)


def other_settings(spec: dict, todo: list[dict], dropped: list[dict]) -> int:
    """
    Count the rows not reused that are of points still to run, made with other settings.

    A row whose input columns (index, design, part, scheme, placement, parameters) are those
    of a point to run, but whose key is not, was made with other engine or design settings
    (or files of other names; see :func:`~adaptive_gripper.experiments.sweep_spec.expand`).

    :param todo: the points to run
    :param dropped: the CSV's rows (as read) whose key no point has
    """
    names = [name for name in columns(spec)[1:] if name not in RESULT_COLUMNS
             and name not in STOP_STEP_COLUMNS]
    wanted = {_inputs_text(point, names) for point in todo}
    return sum(tuple(row.get(name) or '' for name in names) in wanted for row in dropped)


def csv_cell(value: Any) -> str:
    """Return a value as a CSV cell: '' for None, true/false, floats by their repr."""
    if value is None:
        return ''
    if isinstance(value, bool):
        return 'true' if value else 'false'
    if isinstance(value, float):
        return repr(value)
    return str(value)


def parse_row(raw: dict) -> dict:
    """Return a CSV row with its numbers and booleans parsed (empty cells: None)."""
    row: dict = {}
    for key, text in raw.items():
        if not isinstance(text, str):
            row[key] = text
        elif text == '':
            row[key] = None
        elif text in ('true', 'false'):
            row[key] = text == 'true'
        else:
            try:
                row[key] = float(text)
            except ValueError:
                row[key] = text
    return row


def read_rows(path: 'str | Path', header: list[str]) -> dict[str, dict]:
    """
    Return the rows of an existing sweep CSV by key (empty if the file does not exist).

    :raises SpecError: the file was written by a specification with other columns
    """
    file = Path(path)
    if not file.exists() or file.stat().st_size == 0:
        return {}
    with open(file, newline='') as stream:
        reader = csv.DictReader(stream)
        if reader.fieldnames != header:
            raise SpecError(f"{file}: its columns are not this specification's (another "
                            'sweep?): use another --out')
        return {row['key']: row for row in reader if row.get('final_rank') is not None}


def write_sorted(path: 'str | Path', header: list[str], rows: Iterable[dict]) -> None:
    """Rewrite the CSV with its rows sorted by point index (atomically)."""
    file = Path(path)
    ordered = sorted(rows, key=lambda row: int(row['index']))
    temporary = file.with_name(file.name + '.tmp')
    with open(temporary, 'w', newline='') as stream:
        writer = csv.writer(stream, lineterminator='\n')
        writer.writerow(header)
        for row in ordered:
            writer.writerow([csv_cell(row.get(name)) for name in header])
    os.replace(temporary, file)


class _Appender:
    """Appends rows to the CSV as they arrive, so that an interrupted sweep can resume."""

    def __init__(self, path: Path, header: list[str]) -> None:
        fresh = not path.exists() or path.stat().st_size == 0
        self._stream = open(path, 'a', newline='')
        self._writer = csv.writer(self._stream, lineterminator='\n')
        self._header = header
        if fresh:
            self._writer.writerow(header)
            self._stream.flush()

    def add(self, row: dict) -> None:
        self._writer.writerow([csv_cell(row.get(name)) for name in self._header])
        self._stream.flush()

    def close(self) -> None:
        self._stream.close()


# --- engines ------------------------------------------------------------------------------------

ResultCallback = Callable[[dict], None]
# How often the engines look for a stop signal while they wait for points, s.
STOP_CHECK = 0.2


def run_local(work: list[dict], workers: int, on_result: ResultCallback,
              gripper: Any = None) -> None:
    """
    Run tasks on a local process pool (``workers`` processes; 1: in this process).

    :param work: tasks from :func:`tasks`
    :param workers: number of processes, >= 1
    :param on_result: called in this process with each row as it is done
    :param gripper: with one worker, a simulation of the tasks' configuration to run on
    """
    workers = min(workers, len(work))
    if workers <= 1:
        for task in work:
            check_stop()
            on_result(run_point(task, gripper))
        return
    import concurrent.futures
    import multiprocessing
    # fork is quick and safe from a single-threaded parent; from a threaded one (a test
    # runner with ROS executors, say) spawn avoids forking other threads' locks.
    method = 'fork' if threading.active_count() == 1 else 'spawn'
    context = multiprocessing.get_context(method)
    before = set(multiprocessing.active_children())
    pool = concurrent.futures.ProcessPoolExecutor(max_workers=workers, mp_context=context,
                                                  initializer=worker_start,
                                                  initargs=(os.getpid(),))
    try:
        # A stop signal (adaptive_gripper.signals) is raised between two waits (also one that
        # came while the workers were forked: raised in an at-fork hook, it would be dropped).
        with polling():
            futures = [pool.submit(run_point, task) for task in work]
            waiting = set(futures)
            while waiting:
                check_stop()
                done, waiting = concurrent.futures.wait(
                    waiting, timeout=STOP_CHECK, return_when=concurrent.futures.FIRST_COMPLETED)
                for future in done:
                    on_result(future.result())
    except BaseException:
        # Interrupted (Ctrl-C, SIGTERM) or a failed point: the workers go down now, not after
        # the points they run.
        pool.shutdown(wait=False, cancel_futures=True)
        workers_left = set(multiprocessing.active_children()) - before
        for process in workers_left:
            process.terminate()
        for process in workers_left:
            process.join(timeout=5.0)
        raise
    pool.shutdown(wait=True)


def worker_start(parent: int) -> None:
    """
    Start a local worker: it dies with the sweep (pid ``parent``), leaves Ctrl-C to it.

    A forked worker inherits the command's stop handlers; SIGTERM is the plain one again, so
    that the sweep's ``terminate`` ends it (the pool would return a raised stop as the point's
    result and go on).
    """
    die_with_parent(signal.SIGKILL, parent)
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)


def run_dask(work: list[dict], address: str, on_result: ResultCallback) -> None:
    """
    Run tasks on a Dask distributed cluster.

    Each point is one task whose key is its point key, so Dask's own retries (a task lost
    with its worker is rerun on another) cannot duplicate a point.

    :param work: tasks from :func:`tasks`
    :param address: the scheduler, ``tcp://host:port``
    :param on_result: called in this process with each row as it is done
    :raises SpecError: ``distributed`` is not installed, or the scheduler does not answer
    """
    try:
        from distributed import Client
    except ImportError:
        raise SpecError('--scheduler needs the distributed package (pip install '
                        'distributed)') from None
    probe_scheduler(address)
    try:
        client = Client(address, timeout=SCHEDULER_TIMEOUT)
    except Exception as exc:  # noqa: B902 (any failure to connect is one line)
        raise SpecError(f'cannot reach the Dask scheduler at {address}: '
                        f'{type(exc).__name__}: {exc}') from None
    try:
        run_on_client(client, work, on_result, 'sweep-point')
    finally:
        client.close()


def run_on_client(client: Any, work: list[dict], on_result: ResultCallback, prefix: str) -> None:
    """
    Run :func:`run_point` for each task on a connected Dask client, in this process's wait.

    A stop signal is raised between two waits (:mod:`adaptive_gripper.signals`); the tasks not
    done are canceled on the way out.

    :param prefix: the tasks' keys are ``prefix-<point key>``
    """
    from distributed import wait
    futures = client.map(run_point, work, key=[f'{prefix}-{task["key"]}' for task in work],
                         pure=False)
    waiting = set(futures)
    try:
        with polling():
            while waiting:
                check_stop()
                try:
                    done, waiting = wait(waiting, timeout=STOP_CHECK,
                                         return_when='FIRST_COMPLETED')
                except TimeoutError:
                    continue
                for future in done:
                    on_result(future.result())
                    future.release()
    finally:
        client.cancel(list(waiting))


#: Wall time the Dask scheduler gets to answer the first request, s.
SCHEDULER_TIMEOUT = 10.0


def probe_scheduler(address: str, timeout: float = SCHEDULER_TIMEOUT) -> None:
    """
    Check that ``address`` is a Dask scheduler that answers, within ``timeout`` s in all.

    distributed's own connect does not bound its handshake: a server that accepts and never
    answers holds it forever, and one that answers in another protocol (HTTP) can make it try to
    allocate exabytes. The probe sends one ``identity`` request under a wall-time bound.

    :raises SpecError: in one line, naming the address and what went wrong
    """
    import asyncio

    async def identity() -> Any:
        from distributed.comm import connect
        comm = await connect(address, timeout=timeout)
        try:
            await comm.write({'op': 'identity', 'reply': True})
            return await comm.read()
        finally:
            comm.abort()

    try:
        reply = asyncio.run(asyncio.wait_for(identity(), timeout))
    except asyncio.TimeoutError:
        raise SpecError(f'the Dask scheduler at {address} did not answer within {timeout:g} s')\
            from None
    except Exception as exc:  # noqa: B902 (any failure is one line: not a scheduler there)
        text = ' '.join(str(exc).split())[:200] or type(exc).__name__
        raise SpecError(f'cannot reach a Dask scheduler at {address}: {text}') from None
    if not (isinstance(reply, dict) and reply.get('type') == 'Scheduler'):
        raise SpecError(f'{address} answered, but not as a Dask scheduler')


# --- the sweep ----------------------------------------------------------------------------------

ProgressCallback = Callable[[int, int, float, dict], None]


def run_sweep(spec: dict, out: 'str | Path | None', workers: int = 1,
              scheduler: Optional[str] = None,
              progress: Optional[ProgressCallback] = None, gripper: Any = None) -> list[dict]:
    """
    Run a specification's points that ``out`` does not hold yet; write ``out`` sorted.

    :param spec: from :func:`load_spec`
    :param out: the CSV file (created, or resumed: rows with a known key are kept, and a line
        on stderr counts the rows of points made with other engine or design settings, which
        run again); None: run every point and write nothing
    :param workers: local processes (ignored with ``scheduler``)
    :param scheduler: a Dask scheduler address, or None for the local pool
    :param progress: called after each new row with (points done, total, seconds since start,
        the row)
    :param gripper: a simulation of the spec's (single) configuration to run every point on in
        this process (``workers`` and ``scheduler`` are then not used), or None
    :return: every row of the sweep, sorted by index (resumed rows as read from the CSV: text)
    :raises SpecError: ``out`` holds another specification's rows, a point's setup is one the
        simulation cannot take (:func:`check_tasks`), or the scheduler does not answer; each
        before any point runs
    """
    header = columns(spec)
    points = expand(spec)
    path = Path(out) if out is not None else None
    done = read_rows(path, header) if path is not None else {}
    known = {point['key'] for point in points}
    rows = {key: row for key, row in done.items() if key in known}
    todo = [point for point in points if point['key'] not in rows]
    stale = other_settings(spec, todo, [row for key, row in done.items() if key not in known])
    # Everything that can be refused is refused before a file is touched or a point runs.
    work = tasks(spec, todo)
    check_tasks(work)
    if work and scheduler and gripper is None:
        probe_scheduler(scheduler)
    if stale:
        print(f'{stale} rows of {path} were made with other engine/design settings: not '
              'reused (their points run again)', file=sys.stderr, flush=True)
    if path is not None and len(rows) != len(done):
        # Rows of points the specification no longer has (or of other settings) are dropped
        # before appending.
        write_sorted(path, header, rows.values())
    start = time.perf_counter()
    total = len(points)

    if todo:
        appender = _Appender(path, header) if path is not None else None

        def collect(row: dict) -> None:
            rows[row['key']] = row
            if appender is not None:
                appender.add(row)
            if progress is not None:
                progress(len(rows), total, time.perf_counter() - start, row)

        try:
            if gripper is not None:
                run_local(work, 1, collect, gripper)
            elif scheduler:
                run_dask(work, scheduler, collect)
            else:
                run_local(work, workers, collect)
        finally:
            if appender is not None:
                appender.close()
    if path is not None:
        write_sorted(path, header, rows.values())
    return sorted(rows.values(), key=lambda row: int(row['index']))
