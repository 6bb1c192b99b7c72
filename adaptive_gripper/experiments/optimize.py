"""
Design optimisation: an Optuna study whose trials are batches of simulated grasps.

The specification (:mod:`adaptive_gripper.sim.optimize_spec`) names the variables, the family,
the placements and the objectives. The study runs in generations of ``batch`` trials: the
parent asks the sampler (seeded from the spec) for the whole batch, turns each trial into its
grasps (family x schemes x placements, plus the envelope grid when its width is an objective),
runs the grasps it does not hold yet as independent simulations (:func:`run_point` of the sweep
engine) on a local process pool or a Dask cluster, and tells the trials back in their order.
So the sampler sees the same history whatever the number of workers or their speed, and the
same seed gives the same trials and the same best design on one worker or on a cluster.

Every grasp is appended to ``DIR/grasps.csv`` as it arrives (keyed by its inputs): a run that
stopped or crashed resumes by replaying the study from the seed, running only the grasps, and
so the trials, that the record lacks. With ``--scheduler`` the study itself lives on the
cluster (optuna-integration's ``DaskStorage``).

A grasp counts as located only by the success rule (docs/ros/README.md, "When a grasp
succeeds": the grasp answered success) with the simulator's truth agreeing that the part was
on S (a success the truth contradicts is counted, and not as located).
"""

import csv
from dataclasses import dataclass, field
import json
import math
import os
from pathlib import Path
import threading
import time
from typing import Any, Callable, Optional

from adaptive_gripper.control.grasp import ERROR_MOTOR_STALL, ERROR_STALLED, GraspConfig
from adaptive_gripper.experiments.optimize_spec import (assembly, design_document, design_setup,
                                                        OBJECTIVES, OptimizeError,
                                                        shipped_value)
from adaptive_gripper.experiments.sweep import (csv_cell, parse_row, probe_scheduler,
                                                run_on_client, run_point, SCHEDULER_TIMEOUT,
                                                STOP_CHECK, worker_start)
from adaptive_gripper.experiments.sweep_spec import point_key, SpecError
from adaptive_gripper.signals import check_stop, polling

#: Columns of DIR/grasps.csv; ``end`` marks a row written whole.
GRASP_COLUMNS = ('key', 'label', 'part', 'scheme', 'offset', 'yaw', 'success', 'error',
                 'error_code', 'location_time', 'sim_time', 'final_rank', 'truth_on_stop',
                 'truth_gap', 'message', 'end')
_STALL_CODES = (ERROR_STALLED, ERROR_MOTOR_STALL)


class WorkerLost(RuntimeError):
    """A worker process died while running grasps (the record keeps what was finished)."""


# --- the record ---------------------------------------------------------------------------------

class Record:
    """DIR/grasps.csv: every grasp's outcome by key, appended as it arrives."""

    def __init__(self, folder: Path, identity: str) -> None:
        """Open (or create) the record of the study ``identity`` in ``folder``."""
        folder.mkdir(parents=True, exist_ok=True)
        marker = folder / 'study.json'
        if marker.exists():
            try:
                known = json.loads(marker.read_text()).get('identity')
            except ValueError:
                known = None
            if known != identity:
                raise OptimizeError(f'{folder} holds a run of another specification, seed or '
                                    'engine/design settings: use another --out')
        else:
            marker.write_text(json.dumps({'identity': identity}) + '\n')
        self.path = folder / 'grasps.csv'
        self.rows: dict[str, dict] = {}
        damaged = False
        if self.path.exists() and self.path.stat().st_size:
            with open(self.path, newline='') as stream:
                reader = csv.DictReader(stream)
                if tuple(reader.fieldnames or ()) != GRASP_COLUMNS:
                    raise OptimizeError(f'{self.path}: not a grasp record of this version: use '
                                        'another --out')
                for raw in reader:
                    if raw.get('end') != 'ok':
                        damaged = True
                        continue
                    self.rows[raw['key']] = dict(parse_row(raw), key=raw['key'])
        self.loaded = len(self.rows)
        if damaged or not self.path.exists() or not self.path.stat().st_size:
            self._rewrite()
        self._stream = open(self.path, 'a', newline='')
        self._writer = csv.writer(self._stream, lineterminator='\n')

    def _rewrite(self) -> None:
        temporary = self.path.with_name(self.path.name + '.tmp')
        with open(temporary, 'w', newline='') as stream:
            writer = csv.writer(stream, lineterminator='\n')
            writer.writerow(GRASP_COLUMNS)
            for row in self.rows.values():
                writer.writerow([csv_cell(row.get(name)) for name in GRASP_COLUMNS])
        os.replace(temporary, self.path)

    def add(self, row: dict, label: str) -> None:
        """Keep a grasp's row (from :func:`run_point`) and append it to the file."""
        kept = {name: row.get(name) for name in GRASP_COLUMNS}
        kept.update(label=label, end='ok')
        self.rows[row['key']] = kept
        self._writer.writerow([csv_cell(kept.get(name)) for name in GRASP_COLUMNS])
        self._stream.flush()

    def close(self) -> None:
        """Close the file."""
        self._stream.close()


# --- engines ------------------------------------------------------------------------------------

class LocalEngine:
    """Grasps on ``workers`` local processes (1: in this process), one pool for the run."""

    def __init__(self, workers: int) -> None:
        """Start the pool (none for one worker); its workers die with this process."""
        self.name = f'{workers} local worker(s)'
        self._pool = None
        if workers > 1:
            import concurrent.futures
            import multiprocessing
            # fork is quick from a single-threaded parent; from a threaded one, spawn.
            method = 'fork' if threading.active_count() == 1 else 'spawn'
            self._context = multiprocessing.get_context(method)
            self._before = set(multiprocessing.active_children())
            with polling():
                self._pool = concurrent.futures.ProcessPoolExecutor(
                    max_workers=workers, mp_context=self._context, initializer=worker_start,
                    initargs=(os.getpid(),))

    def run(self, work: list[dict], on_result: Callable[[dict], None]) -> None:
        """
        Run the tasks; call ``on_result`` in this process with each row as it is done.

        A stop signal is raised between two waits (:mod:`adaptive_gripper.signals`).

        :raises WorkerLost: a worker process died
        """
        if self._pool is None:
            for task in work:
                check_stop()
                on_result(run_point(task))
            return
        import concurrent.futures
        from concurrent.futures.process import BrokenProcessPool
        try:
            with polling():
                waiting = {self._pool.submit(run_point, task) for task in work}
                while waiting:
                    check_stop()
                    done, waiting = concurrent.futures.wait(
                        waiting, timeout=STOP_CHECK,
                        return_when=concurrent.futures.FIRST_COMPLETED)
                    for future in done:
                        on_result(future.result())
        except BrokenProcessPool as exc:
            self._abort()
            raise WorkerLost(f'a worker process died ({exc})') from None
        except BaseException:
            # Stopped (Ctrl-C, SIGTERM) or failed: the workers go down now, not after their
            # grasps.
            self._abort()
            raise

    def _abort(self) -> None:
        if self._pool is None:
            return
        import multiprocessing
        self._pool.shutdown(wait=False, cancel_futures=True)
        left = set(multiprocessing.active_children()) - self._before
        for process in left:
            process.terminate()
        for process in left:
            process.join(timeout=5.0)
        self._pool = None

    def storage(self) -> Any:
        """Return the study's storage: None (in memory, in this process)."""
        return None

    def close(self) -> None:
        """Stop the pool."""
        if self._pool is not None:
            self._pool.shutdown(wait=True)
            self._pool = None


class DaskEngine:
    """Grasps on a Dask cluster, one task per grasp keyed by the grasp's key."""

    def __init__(self, address: str) -> None:
        """Connect to the scheduler at ``address`` (OptimizeError if it does not answer)."""
        try:
            from distributed import Client
        except ImportError:
            raise OptimizeError('--scheduler needs the distributed package (pip install '
                                'distributed)') from None
        try:
            probe_scheduler(address)
            self.client = Client(address, timeout=SCHEDULER_TIMEOUT)
        except SpecError as exc:
            raise OptimizeError(str(exc)) from None
        except Exception as exc:  # noqa: B902 (any failure to connect is one line)
            raise OptimizeError(f'cannot reach the Dask scheduler at {address}: '
                                f'{type(exc).__name__}: {exc}') from None
        self.name = f'Dask at {address}'

    def run(self, work: list[dict], on_result: Callable[[dict], None]) -> None:
        """Run the tasks; call ``on_result`` in this process with each row as it is done."""
        run_on_client(self.client, work, on_result, 'optimize-grasp')

    def storage(self) -> Any:
        """Return the study's storage on the cluster (optuna-integration's DaskStorage)."""
        from optuna.storages import InMemoryStorage
        from optuna_integration import DaskStorage
        return DaskStorage(InMemoryStorage(), client=self.client)

    def close(self) -> None:
        """Disconnect from the scheduler."""
        self.client.close()


# --- trials -------------------------------------------------------------------------------------

@dataclass
class Evaluation:
    """What a design's grasps of one set of placements measured (NaN: not measured)."""

    grasps: int = 0
    located: int = 0
    stalled: int = 0
    false_successes: int = 0
    mean_time: float = math.nan
    worst_time: float = math.nan
    times: list = field(default_factory=list)
    failures: list = field(default_factory=list)


def evaluate(rows: list[dict]) -> Evaluation:
    """Summarise grasp rows: located (by the success rule, the truth agreeing), stalled, times."""
    result = Evaluation(grasps=len(rows))
    for row in rows:
        if row['success'] and row['truth_on_stop']:
            result.located += 1
            result.times.append(float(row['location_time']))
        else:
            if row['success']:
                result.false_successes += 1
            why = 'answered success off S by the truth' if row['success'] else row['error']
            if row.get('message'):
                why += f' ({row["message"]})'
            result.failures.append(f'{row["part"]} {row["scheme"]} a = '
                                   f'{float(row["offset"]) * 1e3:g} mm: {why}')
        if row['error_code'] is not None and int(row['error_code']) in _STALL_CODES:
            result.stalled += 1
    if result.times:
        result.mean_time = sum(result.times) / len(result.times)
        result.worst_time = max(result.times)
    return result


def envelope_width(rows: list[dict]) -> float:
    """
    Return the largest gap a up to which every grasp of the envelope grid is located, m.

    0 when a grasp at the smallest gap fails (the grid's gaps, every part, scheme and turn).
    """
    width = 0.0
    for offset in sorted({float(row['offset']) for row in rows}):
        at = [row for row in rows if float(row['offset']) == offset]
        if evaluate(at).located < len(at):
            break
        width = offset
    return width


@dataclass
class Trial:
    """One trial: its design, whether it assembles, its grasps and what they measured."""

    number: int
    generation: int
    values: dict
    problem: 'str | None' = None
    tasks: list = field(default_factory=list)
    envelope_tasks: list = field(default_factory=list)
    tuning: Evaluation = field(default_factory=Evaluation)
    width: float = math.nan
    objectives: list = field(default_factory=list)
    constraints: list = field(default_factory=list)
    timeout: float = GraspConfig.timeout

    @property
    def feasible(self) -> bool:
        """Whether every constraint holds (assembles, every grasp located, none stalls)."""
        return bool(self.constraints) and all(c <= 0 for c in self.constraints)


def grasp_tasks(spec: dict, values: dict, setup: dict, placements: list, parts: list,
                schemes: list, label: str) -> list[dict]:
    """Return the sweep-engine tasks of a design: parts x schemes x placements."""
    parameters = {**spec['fixed'], **values}
    work = []
    for part in parts:
        for scheme in schemes:
            for offset, yaw in placements:
                inputs = {'design': spec['design'], 'config': spec['config'],
                          'design_file': spec['design_file'], 'settings': spec['settings'],
                          'part': part,
                          'scheme': scheme, 'offset': offset, 'yaw': yaw,
                          'parameters': parameters}
                work.append(dict(inputs, key=point_key(inputs), index=len(work), label=label,
                                 part_name=part.get('preset') or part.get('shape', 'custom'),
                                 setup=setup))
    return work


def _timeout(setup: dict) -> float:
    return float(setup['grasp'].get('timeout', GraspConfig.timeout))


def _score(spec: dict, trial: Trial, rows: dict, timeout: float) -> None:
    """Fill a trial's measurements, the values told to the sampler and its constraints."""
    if trial.problem is not None:
        trial.objectives = [timeout if OBJECTIVES[name] == 'minimize' else 0.0
                            for name in spec['objectives']]
        trial.constraints = [1.0, 0.0, 0.0]
        return
    mine = [rows[task['key']] for task in trial.tasks]
    trial.tuning = evaluate(mine)
    if trial.envelope_tasks:
        trial.width = envelope_width([rows[task['key']] for task in trial.envelope_tasks])
    # The sampler needs numbers: a grasp not located counts as the time limit.
    failed = trial.tuning.grasps - trial.tuning.located
    penalised = trial.tuning.times + [timeout] * failed
    told = {'mean_time': sum(penalised) / len(penalised), 'worst_time': max(penalised),
            'envelope_width': 0.0 if math.isnan(trial.width) else trial.width}
    trial.objectives = [told[name] for name in spec['objectives']]
    trial.constraints = [0.0, float(failed), float(trial.tuning.stalled)]


#: Names of the constraints told to the sampler (each holds when <= 0).
CONSTRAINTS = ('linkage_does_not_assemble', 'grasps_not_located', 'grasps_stalled')


def make_sampler(spec: dict) -> Any:
    """Return the seeded sampler the specification names ('auto': TPE, NSGA-II for several)."""
    import optuna
    kind = spec['sampler']
    if kind == 'auto':
        kind = 'nsga2' if len(spec['objectives']) > 1 else 'tpe'
    if kind == 'tpe':
        return optuna.samplers.TPESampler(seed=spec['seed'], n_startup_trials=spec['batch'])
    if kind == 'nsga2':
        return optuna.samplers.NSGAIISampler(population_size=spec['batch'], seed=spec['seed'])
    return optuna.samplers.RandomSampler(seed=spec['seed'])


def dominates(a: list, b: list, directions: list[str]) -> bool:
    """Whether objective values ``a`` Pareto-dominate ``b``."""
    signs = [1.0 if d == 'minimize' else -1.0 for d in directions]
    better = [sa * x <= sa * y for sa, x, y in zip(signs, a, b)]
    strictly = [sa * x < sa * y for sa, x, y in zip(signs, a, b)]
    return all(better) and any(strictly)


def pareto(trials: list[Trial], directions: list[str]) -> list[Trial]:
    """Return the feasible trials no other feasible trial dominates, by trial number."""
    feasible = [t for t in trials if t.feasible]
    return [t for t in feasible
            if not any(dominates(o.objectives, t.objectives, directions) for o in feasible)]


def best_trial(trials: list[Trial], directions: list[str]) -> 'Trial | None':
    """Return the Pareto trial best in the first objective (ties: the lowest number)."""
    front = pareto(trials, directions)
    if not front:
        return None
    sign = 1.0 if directions[0] == 'minimize' else -1.0
    return min(front, key=lambda t: (sign * t.objectives[0], t.number))


# --- the study ----------------------------------------------------------------------------------

Progress = Callable[[str], None]


@dataclass
class Outcome:
    """What a run produced: the trials, the best one, the final comparison, the counts."""

    trials: list
    best: 'Trial | None'
    front: list
    final: dict
    grasps_run: int
    grasps_loaded: int
    engine: str
    trials_loaded: int = 0


class _Runner:
    """Runs tasks on an engine into the record, with progress lines."""

    def __init__(self, engine: Any, record: Record, progress: Progress) -> None:
        self.engine, self.record, self.progress = engine, record, progress
        self.ran = 0

    def run(self, work: list[dict], what: str) -> None:
        seen: set = set()
        todo = []
        for task in work:
            if task['key'] not in self.record.rows and task['key'] not in seen:
                seen.add(task['key'])
                todo.append(task)
        distinct = {task['key'] for task in work}
        self.progress(f'{what}: {len(todo)} grasps to run, {len(distinct) - len(todo)} from the '
                      f'record ({len(work) - len(distinct)} more shared by trials or sets)')
        if not todo:
            return
        start, last = time.monotonic(), [time.monotonic()]
        labels = {task['key']: task['label'] for task in todo}

        def collect(row: dict) -> None:
            self.record.add(row, labels[row['key']])
            self.ran += 1
            done = sum(task['key'] in self.record.rows for task in todo)
            now = time.monotonic()
            if now - last[0] >= 2.0 and done < len(todo):
                last[0] = now
                rate = done / (now - start)
                self.progress(f'{what}: {done}/{len(todo)} grasps, ETA '
                              f'{(len(todo) - done) / rate:.0f} s')

        self.engine.run(todo, collect)


def _design_tasks(spec: dict, values: dict, label: str, sets: dict) -> tuple:
    """Return (problem, {set name: tasks}) of a design over named placement sets."""
    try:
        setup, problem = design_setup(values, spec['_base'], spec['fixed'])
    except ValueError as exc:
        return str(exc), {}, None
    schemes = sorted({scheme for _, _, listed in sets.values() for scheme in listed})
    problem = problem or assembly(setup['sim'], schemes)
    if problem is not None:
        return problem, {}, setup
    work = {name: grasp_tasks(spec, values, setup, placements, parts, listed, f'{label}:{name}')
            for name, (placements, parts, listed) in sets.items()}
    return None, work, setup


def optimize(spec: dict, out: 'str | Path', trials: 'int | None' = None, workers: int = 1,
             scheduler: Optional[str] = None, progress: Optional[Progress] = None) -> Outcome:
    """
    Run (or resume) the study of ``spec`` into ``out``; write its outputs.

    :param spec: from :func:`adaptive_gripper.sim.optimize_spec.load_spec`
    :param out: the run's folder (created; a folder of the same specification is resumed)
    :param trials: how many trials (None: the spec's)
    :param workers: local processes (1: in this process; ignored with ``scheduler``)
    :param scheduler: a Dask scheduler address, or None
    :param progress: called with each progress line
    :raises OptimizeError: ``out`` holds another specification's run, or no scheduler answers
    :raises WorkerLost: a worker process died (run again to resume)
    """
    import optuna
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    progress = progress or (lambda line: None)
    folder = Path(out)
    total = spec['trials'] if trials is None else trials
    # The scheduler is reached before the folder is made: bad input changes nothing.
    engine = DaskEngine(scheduler) if scheduler else LocalEngine(workers)
    try:
        record = Record(folder, spec['identity'])
    except BaseException:
        engine.close()
        raise
    try:
        runner = _Runner(engine, record, progress)
        directions = [OBJECTIVES[name] for name in spec['objectives']]
        study = optuna.create_study(directions=directions, sampler=make_sampler(spec),
                                    storage=engine.storage(),
                                    study_name=f'adaptive_gripper-{spec["identity"]}')
        if spec['start_from_shipped']:
            # Trial 0 is the shipped design: a feasible parent for the first generations.
            study.enqueue_trial({v.name: shipped_value(v.name, spec['_base'])
                                 for v in spec['variables']})
        done: list[Trial] = []
        trials_loaded = 0
        generations = math.ceil(total / spec['batch'])
        sets = {'tuning': (spec['placements'], spec['family'], spec['schemes'])}
        if 'envelope_width' in spec['objectives']:
            sets['envelope'] = (spec['envelope'], spec['family'], spec['schemes'])
        for generation in range(generations):
            count = min(spec['batch'], total - generation * spec['batch'])
            asked, batch = [], []
            for _ in range(count):
                handle = study.ask()
                values = {v.name: handle.suggest_float(v.name, v.low, v.high, log=v.log)
                          for v in spec['variables']}
                problem, work, setup = _design_tasks(spec, values, f'trial {handle.number}',
                                                     sets)
                trial = Trial(handle.number, generation, values, problem,
                              work.get('tuning', []), work.get('envelope', []))
                if setup is not None:
                    trial.timeout = _timeout(setup)
                asked.append(handle)
                batch.append(trial)
            recorded = sum(trial.problem is None and all(
                task['key'] in record.rows for task in trial.tasks + trial.envelope_tasks)
                for trial in batch)
            trials_loaded += recorded
            runner.run([t for trial in batch for t in trial.tasks + trial.envelope_tasks],
                       f'generation {generation + 1}/{generations} (trials {batch[0].number}-'
                       f'{batch[-1].number}, {recorded} of them whole in the record)')
            for handle, trial in zip(asked, batch):
                _score(spec, trial, record.rows, trial.timeout)
                for name, value in zip(CONSTRAINTS, trial.constraints):
                    handle.set_constraint(name, value)
                study.tell(handle, trial.objectives)
                done.append(trial)
            write_trials(folder / 'trials.csv', spec, done, directions)
            best = best_trial(done, directions)
            feasible = sum(t.feasible for t in done)
            progress(f'generation {generation + 1}/{generations} told: {feasible} of '
                     f'{len(done)} trials feasible; best '
                     + (f'trial {best.number}: ' + ', '.join(
                         f'{n} {v:.4g}' for n, v in zip(spec['objectives'], best.objectives))
                        if best else 'none yet'))
        best = best_trial(done, directions)
        front = pareto(done, directions)
        final = _final(spec, best, runner)
    finally:
        engine.close()
        record.close()
    outcome = Outcome(done, best, front, final, runner.ran, record.loaded, engine.name,
                      trials_loaded)
    write_design_file(folder, spec, outcome)
    return outcome


def _final(spec: dict, best: 'Trial | None', runner: _Runner) -> dict:
    """
    Evaluate the shipped and the best design on the held-out set, Table I, the envelope.

    And on the robustness set when the spec has one (placements beyond the envelope, compared
    only).
    """
    table1 = [spec['table1']['offset'], 0.0]
    from adaptive_gripper.experiments.sweep_spec import load_spec as load_sweep_spec
    table1_parts = load_sweep_spec({'parts': spec['table1']['parts']},
                                   base=spec['_base'])['parts']
    schemes = spec['schemes']
    sets = {'tuning': (spec['placements'], spec['family'], schemes),
            'held_out': (spec['held_out'], spec['family'], schemes),
            'table1': ([tuple(table1)], table1_parts, ['basic', 'joint_b_fixed']),
            'envelope': (spec['envelope'], spec['family'], schemes)}
    if spec.get('robustness'):
        sets['robustness'] = (spec['robustness'], spec['family'], schemes)
    designs = {'shipped': {}}
    if best is not None:
        designs['best'] = best.values
    prepared = {name: _design_tasks(spec, values, name, sets)
                for name, values in designs.items()}
    runner.run([t for _, work, _ in prepared.values() for tasks in work.values() for t in tasks],
               'held-out comparison of the best and the shipped design')
    final = {}
    for name, (problem, work, _) in prepared.items():
        if problem is not None:
            final[name] = {'problem': problem}
            continue
        rows = {key: [runner.record.rows[t['key']] for t in tasks] for key, tasks in work.items()}
        final[name] = {'problem': None, 'rows': rows,
                       **{key: evaluate(value) for key, value in rows.items()},
                       'width': envelope_width(rows['envelope'])}
    return final


# --- outputs ------------------------------------------------------------------------------------

def _number(value: float) -> str:
    return '' if value is None or (isinstance(value, float) and math.isnan(value)) else repr(
        float(value))


def write_trials(path: Path, spec: dict, trials: list[Trial], directions: list[str]) -> None:
    """Write DIR/trials.csv: one row per trial (no wall times: the file depends on the seed)."""
    front = {t.number for t in pareto(trials, directions)}
    names = [v.name for v in spec['variables']]
    header = (['trial', 'generation'] + names
              + ['assembles', 'reason', 'grasps', 'located', 'stalled', 'false_successes',
                 'mean_time', 'worst_time', 'envelope_width']
              + [f'objective_{n}' for n in spec['objectives']]
              + ['feasible', 'pareto'])
    temporary = path.with_name(path.name + '.tmp')
    with open(temporary, 'w', newline='') as stream:
        writer = csv.writer(stream, lineterminator='\n')
        writer.writerow(header)
        for t in trials:
            e = t.tuning
            reason = t.problem or '; '.join(e.failures)
            writer.writerow([t.number, t.generation] + [repr(t.values[n]) for n in names]
                            + [csv_cell(t.problem is None), reason, e.grasps, e.located,
                               e.stalled, e.false_successes, _number(e.mean_time),
                               _number(e.worst_time), _number(t.width)]
                            + [repr(float(v)) for v in t.objectives]
                            + [csv_cell(t.feasible), csv_cell(t.number in front)])
    os.replace(temporary, path)


def write_design(path: Path, spec: dict, trial: Trial) -> None:
    """
    Write a trial's design as a design file (``config/design/adaptive.yaml``'s schema).

    ``simulate --design-file``, a sweep's ``design_file`` and the driver's ``design_file``
    parameter load it; its header says where it comes from.
    """
    import yaml
    setup, _ = design_setup(trial.values, spec['_base'], spec['fixed'])
    document = design_document(setup, str(path))
    pairs = zip(spec['objectives'], trial.objectives)
    told = ', '.join(f'{name} {value:.6g}' for name, value in pairs)
    lines = [f'# The best design of {spec.get("_source", "a specification")}: trial '
             f'{trial.number} (seed {spec["seed"]}), written by adaptive-gripper optimize.',
             f'# On the tuning placements: {told}.',
             '# The variables chosen (the rest is the base design, '
             f'{spec["design_file"] or "config/design/adaptive.yaml"}):']
    lines += [f'#   {name}: {value!r}' for name, value in trial.values.items()]
    if 'drive.voltage' in trial.values:
        lines.append('# drive.voltage is the supply; the grasps closed at it too (the '
                     "driver's close_voltage parameter).")
    if spec['fixed']:
        held = ', '.join(f'{k} = {v:g}' for k, v in spec['fixed'].items())
        lines.append(f'# Held while tuning: {held}')
    path.write_text('\n'.join(lines) + '\n' + yaml.safe_dump(document, sort_keys=False))


def write_design_file(folder: Path, spec: dict, outcome: Outcome) -> None:
    """Write DIR/best_design.yaml (removed when no trial is feasible)."""
    design = folder / 'best_design.yaml'
    if outcome.best is not None:
        write_design(design, spec, outcome.best)
    elif design.exists():
        design.unlink()
