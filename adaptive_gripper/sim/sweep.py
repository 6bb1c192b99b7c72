"""
Design sweeps: many simulated grasps over design, motor, grasp and placement parameters.

A sweep specification (YAML, ``config/sweeps/*.yaml``) names the design and its base
configuration, the parameters to vary (grid lists, ``{first, last, step}`` ranges, or seeded
uniform ``{low, high}`` draws), the parts, schemes, offsets and yaws. :func:`expand` turns it
into points, each a self-contained description of one grasp with a stable key of its inputs;
:func:`run_point` runs one point (in any process: it builds or reuses a simulation of its own);
:func:`run_sweep` runs the points that the output CSV does not hold yet on a local process pool
or a Dask cluster and writes one row per grasp, sorted by the point's index.

Parameter names (SI units, the config files' names):

- ``sim.<path>``: a value of the simulation configuration (``config/sim_<design>.yaml``),
  dotted, list items by index: ``sim.linkage.springs.joint_b.stiffness``,
  ``sim.linkage.points.B.0``, ``sim.simulation.solver_iterations``;
- ``motor.<name>``: the DC motor (``config/motor.yaml``): ``motor.gear_ratio``;
- ``driver.<name>``: the driver's settings (``config/gripper_driver.yaml``):
  ``driver.control_rate``;
- ``grasp.<name>``: the grasp executor (:class:`~adaptive_gripper.grasp.GraspConfig`):
  ``grasp.current_limit``, ``grasp.close_voltage``, ``grasp.timeout``;
- ``part.radius``, ``part.length``: the part's size (overrides the spec's part);
- ``offset``, ``yaw``: the part's placement (instead of the spec's lists);
- ``drive.voltage``: the supply voltage and the closing voltage together, V (the drive speed:
  the gearmotor's no-load speed is proportional to it);
- ``linkage.crank_scale``: the adaptive design's crank length |OE| (input link 3 with spring
  link 9, locked) as a factor of the configured one: the motor pivot O and the pivot Q of
  link 8 move along the line E-O, so that the contour 4-5-6-7 and the rubber plate stay where
  they are in the open pose and O-E-F-Q stays a parallelogram.
"""

import csv
from dataclasses import asdict, fields, replace
import hashlib
import itertools
import json
import math
import os
from pathlib import Path
import threading
import time
from typing import Any, Callable, Iterable, Optional

from adaptive_gripper.documents import read_document
from adaptive_gripper.grasp import GraspConfig, SCHEMES
from adaptive_gripper.hardware.motor import load_motor_params, MotorParams
from adaptive_gripper.parts import make_part, PRESETS
from adaptive_gripper.sim.model import load_config
import numpy as np

#: Columns of every sweep CSV before the parameters' columns.
INPUT_COLUMNS = ('key', 'index', 'design', 'part', 'scheme', 'offset', 'yaw')
#: Columns of every sweep CSV after the parameters' columns (the grasp's outcome).
RESULT_COLUMNS = ('success', 'error', 'error_code', 'location_time', 'sim_time', 'final_rank')
#: Namespaces of parameter names (see the module's docstring).
NAMESPACES = ('sim', 'motor', 'driver', 'grasp', 'part', 'drive', 'linkage')
#: Top-level keys a specification may have.
SPEC_KEYS = {'design', 'config', 'seed', 'samples', 'parts', 'schemes', 'offsets', 'yaws',
             'parameters', 'plot', 'description'}
#: Times in the rows are rounded to this many decimals of a second (see :func:`_rounded`).
TIME_DIGITS = 9
_PART_KEYS = {'preset', 'shape', 'radius', 'length', 'section'}
_MAX_POINTS = 1_000_000


class SpecError(ValueError):
    """A sweep specification that cannot be run; the message names the offending entry."""


# --- specification ------------------------------------------------------------------------------

def _range(where: str, value: dict) -> list[float]:
    """Expand ``{first, last, step}`` (the last value included when on the step)."""
    if set(value) != {'first', 'last', 'step'}:
        raise SpecError(f'{where}: a range needs exactly first, last and step, got '
                        f'{sorted(value)}')
    first, last, step = (_float(f'{where}.{name}', value[name])
                         for name in ('first', 'last', 'step'))
    if step <= 0 or last < first:
        raise SpecError(f'{where}: a range needs a positive step and first <= last')
    count = int(math.floor((last - first) / step + 1e-9)) + 1
    if count > _MAX_POINTS:
        raise SpecError(f'{where}: {count} values is too many')
    # Rounded to 12 digits so that 0.1 + 3 * 0.1 and 0.4 are the same point.
    return [round(first + step * k, 12) for k in range(count)]


def _float(where: str, value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise SpecError(f'{where}: expected a number, got {value!r}')
    if not math.isfinite(value):
        raise SpecError(f'{where}: expected a finite number, got {value!r}')
    return float(value)


def _values(where: str, value: Any) -> list:
    """Return the list of a grid entry: a list, a ``{first, last, step}`` range, or a scalar."""
    if isinstance(value, dict):
        return _range(where, value)
    items = value if isinstance(value, list) else [value]
    if not items:
        raise SpecError(f'{where}: needs at least one value')
    return items


def _path_in(config: dict, path: list[str], where: str) -> tuple[Any, Any]:
    """Return (container, key) of a dotted path in a configuration; SpecError if absent."""
    node: Any = config
    for depth, part in enumerate(path):
        last = depth == len(path) - 1
        if isinstance(node, dict) and part in node:
            if last:
                return node, part
            node = node[part]
        elif isinstance(node, list) and part.isdigit() and int(part) < len(node):
            if last:
                return node, int(part)
            node = node[int(part)]
        else:
            raise SpecError(f'{where}: the configuration has no {".".join(path[:depth + 1])}')
    raise SpecError(f'{where}: empty path')


def _check_name(name: str, design: str, config: dict) -> None:
    """Raise SpecError if ``name`` is not a parameter this design's sweep can set."""
    space, _, rest = name.partition('.')
    where = f'parameters.{name}'
    if name in ('offset', 'yaw'):
        return
    if space not in NAMESPACES or not rest:
        raise SpecError(f'{where}: unknown parameter: expected offset, yaw or one of '
                        f'{", ".join(s + ".NAME" for s in NAMESPACES)}')
    known = {'motor': {item.name for item in fields(MotorParams)},
             'grasp': {item.name for item in fields(GraspConfig)},
             'driver': {'control_rate', 'stall_window'},
             'part': {'radius', 'length'}, 'drive': {'voltage'},
             'linkage': {'crank_scale'}}
    if space == 'sim':
        container, key = _path_in(config, rest.split('.'), where)
        if isinstance(container[key], (dict, list)):
            raise SpecError(f'{where}: names a section, not a value')
    elif rest not in known[space]:
        raise SpecError(f'{where}: unknown {space} parameter: expected one of '
                        f'{", ".join(sorted(known[space]))}')
    if space == 'linkage' and design != 'adaptive':
        raise SpecError(f'{where}: only the adaptive design has the crank')


def _parts(spec: dict) -> list[dict]:
    raw = spec.get('parts', ['T1'])
    raw = raw if isinstance(raw, list) else [raw]
    if not raw:
        raise SpecError('parts: needs at least one part')
    parts = []
    for k, item in enumerate(raw):
        entry = {'preset': item} if isinstance(item, str) else item
        if not isinstance(entry, dict) or not set(entry) <= _PART_KEYS:
            raise SpecError(f'parts[{k}]: expected a preset name ({", ".join(PRESETS)}) or a '
                            f'mapping of {", ".join(sorted(_PART_KEYS))}, got {item!r}')
        parts.append(dict(entry))
    return parts


def load_spec(source: 'str | Path | dict', base: 'dict | None' = None) -> dict:
    """
    Read and validate a sweep specification.

    :param source: a YAML/JSON file or the mapping itself
    :param base: a simulation configuration already read (a dict as :func:`load_config`
        returns) to use instead of the spec's ``config`` file, or None
    :return: the specification with defaults filled in: ``design``, ``config`` ('' for the
        packaged one), ``seed``, ``samples``, ``parts`` (list of part mappings), ``schemes``,
        ``offsets`` and ``yaws`` (lists, m and rad), ``parameters`` (name -> list of values or
        ``{'low': , 'high': }``), ``plot``; ``_base`` holds the base simulation configuration
    :raises SpecError: naming the entry that is wrong
    """
    if isinstance(source, dict):
        spec, origin = dict(source), 'specification'
    else:
        try:
            spec, origin = read_document(Path(source)), str(source)
        except (OSError, ValueError) as exc:
            raise SpecError(f'{source}: {exc}') from None
    if not isinstance(spec, dict):
        raise SpecError(f'{origin}: expected a mapping')
    unknown = sorted(set(spec) - SPEC_KEYS)
    if unknown:
        raise SpecError(f'unknown key(s) {", ".join(unknown)}: expected '
                        f'{", ".join(sorted(SPEC_KEYS))}')
    design = spec.get('design', 'adaptive')
    if design not in ('adaptive', 'rigid'):
        raise SpecError(f'design: expected adaptive or rigid, got {design!r}')
    config_file = spec.get('config') or ''
    try:
        base = base if base is not None else load_config(config_file or None, design)
    except (OSError, ValueError) as exc:
        raise SpecError(f'config: {exc}') from None
    seed = spec.get('seed', 0)
    samples = spec.get('samples', 0)
    for name, value in (('seed', seed), ('samples', samples)):
        if isinstance(value, bool) or not isinstance(value, int) or value < 0:
            raise SpecError(f'{name}: expected a non-negative integer, got {value!r}')
    schemes = [str(s) for s in _values('schemes', spec.get('schemes', ['basic']))]
    for scheme in schemes:
        if scheme not in SCHEMES:
            raise SpecError(f'schemes: unknown scheme {scheme!r}: expected '
                            f'{", ".join(SCHEMES)}')
        if design == 'rigid' and scheme != 'basic':
            raise SpecError('schemes: the rigid design has the basic scheme only')
    offsets = [_float('offsets', v) for v in _values('offsets', spec.get('offsets', [0.03]))]
    yaws = [_float('yaws', v) for v in _values('yaws', spec.get('yaws', [0.0]))]
    raw_parameters = spec.get('parameters') or {}
    if not isinstance(raw_parameters, dict):
        raise SpecError('parameters: expected a mapping of name -> values')
    parameters: dict[str, Any] = {}
    for name, value in raw_parameters.items():
        name = str(name)
        _check_name(name, design, base)
        where = f'parameters.{name}'
        if isinstance(value, dict) and set(value) == {'low', 'high'}:
            low, high = _float(f'{where}.low', value['low']), _float(f'{where}.high',
                                                                     value['high'])
            if not low < high:
                raise SpecError(f'{where}: a random range needs low < high')
            if not samples:
                raise SpecError(f'{where}: a random range needs samples >= 1')
            parameters[name] = {'low': low, 'high': high}
        else:
            items = _values(where, value)
            parameters[name] = [_float(where, v) for v in items]
    if samples and not any(isinstance(v, dict) for v in parameters.values()):
        raise SpecError('samples: given, but no parameter has a random {low, high} range')
    parts = _parts(spec)
    for k, entry in enumerate(parts):
        try:
            make_part(**_part_args(entry, {}))
        except (TypeError, ValueError) as exc:
            if not ({'part.radius', 'part.length'} & set(parameters)):
                raise SpecError(f'parts[{k}]: {exc}') from None
    plot = spec.get('plot') or {}
    if not isinstance(plot, dict) or not set(plot) <= {'x', 'y', 'metric', 'baseline'}:
        raise SpecError('plot: expected a mapping of x, y, metric and baseline ([x, y])')
    spec.update(design=design, config=config_file, seed=seed, samples=samples, parts=parts,
                schemes=schemes, offsets=offsets, yaws=yaws, parameters=parameters, plot=plot,
                _base=base)
    points = expand(spec)
    if not points:
        raise SpecError('the specification has no points')
    keys: dict[str, int] = {}
    for point in points:
        if point['key'] in keys:
            raise SpecError(f'points {keys[point["key"]]} and {point["index"]} are the same '
                            'grasp (a value listed twice?)')
        keys[point['key']] = point['index']
    for point in points:
        try:
            make_part(**_part_args(point['part'], point['parameters']))
        except (TypeError, ValueError) as exc:
            raise SpecError(f'point {point["index"]} ({point["part_name"]}): {exc}') from None
    return spec


def _part_args(entry: dict, parameters: dict) -> dict:
    args = {key: entry[key] for key in _PART_KEYS if key in entry}
    for key in ('radius', 'length'):
        if f'part.{key}' in parameters:
            args[key] = parameters[f'part.{key}']
    return args


# --- points -------------------------------------------------------------------------------------

def point_key(inputs: dict) -> str:
    """
    Return the stable key of a point's inputs: 16 hex digits of their SHA-1.

    :param inputs: JSON-ready values (design, configuration file, part, scheme, offset, yaw,
        parameters); floats are hashed by their shortest repr, so a rerun finds the same key
    """
    text = json.dumps(inputs, sort_keys=True, separators=(',', ':'))
    return hashlib.sha1(text.encode()).hexdigest()[:16]


def _part_name(entry: dict) -> str:
    return entry.get('preset') or entry.get('shape', 'custom')


def expand(spec: dict) -> list[dict]:
    """
    Return the points of a specification, in a fixed order.

    The order is: random sample (outermost; one sample if no parameter is random), then the
    grid parameters in the spec's order, then part, scheme, offset, yaw (innermost). Random
    values of sample k are drawn from ``numpy.random.default_rng([seed, k])`` in the spec's
    parameter order, so every part and scheme of a sample sees the same design, and a point's
    values do not depend on which process expands the spec.

    :param spec: a specification from :func:`load_spec`
    :return: one dict per point: ``index``, ``key``, ``design``, ``config``, ``part`` (its
        mapping), ``part_name``, ``scheme``, ``offset`` (m), ``yaw`` (rad), ``parameters``
        (name -> value, spec order)
    """
    parameters = spec['parameters']
    grid = [(name, values) for name, values in parameters.items() if isinstance(values, list)]
    random_names = [name for name, values in parameters.items() if isinstance(values, dict)]
    samples = spec['samples'] if random_names else 1
    names = list(parameters)
    offsets = [None] if 'offset' in parameters else spec['offsets']
    yaws = [None] if 'yaw' in parameters else spec['yaws']
    points = []
    for sample in range(samples):
        drawn = {}
        if random_names:
            rng = np.random.default_rng([spec['seed'], sample])
            drawn = {name: float(rng.uniform(parameters[name]['low'], parameters[name]['high']))
                     for name in random_names}
        for combo in itertools.product(*(values for _, values in grid)):
            chosen = dict(zip((name for name, _ in grid), combo), **drawn)
            values = {name: chosen[name] for name in names}
            for part, scheme, offset, yaw in itertools.product(spec['parts'], spec['schemes'],
                                                               offsets, yaws):
                offset = values.get('offset', offset)
                yaw = values.get('yaw', yaw)
                inputs = {'design': spec['design'], 'config': spec['config'], 'part': part,
                          'scheme': scheme, 'offset': offset, 'yaw': yaw,
                          'parameters': {k: v for k, v in values.items()
                                         if k not in ('offset', 'yaw')}}
                point = dict(inputs, index=len(points), key=point_key(inputs),
                             part_name=_part_name(part))
                points.append(point)
                if len(points) > _MAX_POINTS:
                    raise SpecError(f'more than {_MAX_POINTS} points')
    return points


def columns(spec: dict) -> list[str]:
    """Return the CSV header of a specification's sweep."""
    names = [name for name in spec['parameters'] if name not in ('offset', 'yaw')]
    return list(INPUT_COLUMNS) + names + list(RESULT_COLUMNS)


# --- one point ----------------------------------------------------------------------------------

def point_setup(point: dict, base: dict) -> dict:
    """
    Resolve a point into what a simulation needs (JSON-ready).

    :param point: a point from :func:`expand`
    :param base: the base simulation configuration (as :func:`load_config` returns it)
    :return: ``sim`` (the configuration dict), ``motor`` (MotorParams fields), ``driver``
        (DriverSettings overrides), ``grasp`` (GraspConfig overrides)
    """
    sim = json.loads(json.dumps(base))
    motor = asdict(load_motor_params())
    driver: dict[str, float] = {}
    grasp: dict[str, float] = {}
    for name, value in point['parameters'].items():
        space, _, rest = name.partition('.')
        if space == 'sim':
            container, key = _path_in(sim, rest.split('.'), name)
            container[key] = type(container[key])(value) if isinstance(
                container[key], int) and not isinstance(container[key], bool) else value
        elif space == 'motor':
            motor[rest] = value
        elif space == 'driver':
            driver[rest] = value
        elif space == 'grasp':
            grasp[rest] = value
        elif name == 'drive.voltage':
            motor['supply_voltage'] = value
            grasp['close_voltage'] = value
        elif name == 'linkage.crank_scale':
            _scale_crank(sim, value)
    return {'sim': sim, 'motor': motor, 'driver': driver, 'grasp': grasp}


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
        ``error_code``, ``location_time`` (s, None on failure), ``sim_time`` (s),
        ``final_rank`` (the last locating snapshot's rank, None if none), and, not in the CSV,
        ``wall_time`` and ``cpu_time`` (s)
    """
    from adaptive_gripper.sim.run import driver_settings, run_grasp
    setup = task['setup']
    wall, cpu = time.perf_counter(), time.process_time()
    row = {name: task[name] for name in ('key', 'index', 'design', 'scheme', 'offset', 'yaw')}
    row['part'] = task['part_name']
    row.update(task['parameters'])
    last: dict[str, Any] = {}

    def keep_rank(_wall: float, _state: Any, snapshot: Any) -> None:
        last['rank'] = int(snapshot.rank)

    try:
        settings = replace(driver_settings(), **setup['driver'])
        config = replace(settings.grasp_config(), **setup['grasp'])
        part = make_part(**_part_args(task['part'], task['parameters']))
        gripper = gripper or _simulation(task['design'], setup['sim'], setup['motor'])
        run = run_grasp(gripper, part, task['scheme'], task['offset'], task['yaw'],
                        config=config, settings=settings, on_progress=keep_rank)
        row.update(success=bool(run.success), error=run.error, error_code=int(run.error_code),
                   location_time=_rounded(run.location_time), sim_time=_rounded(run.sim_time))
    except ValueError as exc:
        # A goal or design the simulation refuses: a result of the sweep, not a crash.
        row.update(success=False, error='invalid', error_code=1, location_time=None,
                   sim_time=0.0, message=' '.join(str(exc).split()))
    row['final_rank'] = last.get('rank')
    row['wall_time'] = time.perf_counter() - wall
    row['cpu_time'] = time.process_time() - cpu
    return row


def tasks(spec: dict, points: Iterable[dict]) -> list[dict]:
    """Return the points with their resolved ``setup`` (see :func:`point_setup`)."""
    return [dict(point, setup=point_setup(point, spec['_base'])) for point in points]


# --- CSV ----------------------------------------------------------------------------------------

def _cell(value: Any) -> str:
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
            writer.writerow([_cell(row.get(name)) for name in header])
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
        self._writer.writerow([_cell(row.get(name)) for name in self._header])
        self._stream.flush()

    def close(self) -> None:
        self._stream.close()


# --- engines ------------------------------------------------------------------------------------

ResultCallback = Callable[[dict], None]


def run_local(work: list[dict], workers: int, on_result: ResultCallback,
              gripper: Any = None) -> None:
    """
    Run tasks on a local process pool (``workers`` processes; 1: in this process).

    :param work: tasks from :func:`tasks`
    :param workers: number of processes, >= 1
    :param on_result: called in this process with each row as it is done
    :param gripper: with one worker, a simulation of the tasks' configuration to run on
    """
    if workers <= 1:
        for task in work:
            on_result(run_point(task, gripper))
        return
    import concurrent.futures
    import multiprocessing
    # fork is quick and safe from a single-threaded parent; from a threaded one (a test
    # runner with ROS executors, say) spawn avoids forking other threads' locks.
    method = 'fork' if threading.active_count() == 1 else 'spawn'
    context = multiprocessing.get_context(method)
    with concurrent.futures.ProcessPoolExecutor(max_workers=workers,
                                                mp_context=context) as pool:
        futures = [pool.submit(run_point, task) for task in work]
        try:
            for future in concurrent.futures.as_completed(futures):
                on_result(future.result())
        except BaseException:
            for future in futures:
                future.cancel()
            raise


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
        from distributed import as_completed, Client
    except ImportError:
        raise SpecError('--scheduler needs the distributed package (pip install '
                        'distributed)') from None
    try:
        client = Client(address, timeout=10)
    except (OSError, TimeoutError) as exc:
        raise SpecError(f'cannot reach the Dask scheduler at {address}: {exc}') from None
    try:
        futures = client.map(run_point, work, key=[f'sweep-point-{t["key"]}' for t in work],
                             pure=False)
        for future in as_completed(futures):
            on_result(future.result())
            future.release()
    finally:
        client.close()


# --- the sweep ----------------------------------------------------------------------------------

ProgressCallback = Callable[[int, int, float, dict], None]


def run_sweep(spec: dict, out: 'str | Path | None', workers: int = 1,
              scheduler: Optional[str] = None,
              progress: Optional[ProgressCallback] = None, gripper: Any = None) -> list[dict]:
    """
    Run a specification's points that ``out`` does not hold yet; write ``out`` sorted.

    :param spec: from :func:`load_spec`
    :param out: the CSV file (created, or resumed: rows with a known key are kept); None: run
        every point and write nothing
    :param workers: local processes (ignored with ``scheduler``)
    :param scheduler: a Dask scheduler address, or None for the local pool
    :param progress: called after each new row with (points done, total, seconds since start,
        the row)
    :param gripper: a simulation of the spec's (single) configuration to run every point on in
        this process (``workers`` and ``scheduler`` are then not used), or None
    :return: every row of the sweep, sorted by index (resumed rows as read from the CSV: text)
    :raises SpecError: ``out`` holds another specification's rows
    """
    header = columns(spec)
    points = expand(spec)
    path = Path(out) if out is not None else None
    done = read_rows(path, header) if path is not None else {}
    known = {point['key'] for point in points}
    rows = {key: row for key, row in done.items() if key in known}
    todo = [point for point in points if point['key'] not in rows]
    if path is not None and len(rows) != len(done):
        # Rows of points the specification no longer has are dropped before appending.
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
            work = tasks(spec, todo)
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
