"""``adaptive-gripper sweep``: many simulated grasps from a specification, locally or on Dask."""

import argparse
import math
import os
from pathlib import Path
import sys
import time

from adaptive_gripper.cli.common import check_output_file, CliError
from adaptive_gripper.files import sweep_spec_path

HELP = 'a design sweep of simulated grasps (local processes or a Dask cluster) into a CSV'

# Progress lines on stderr at most this often (wall time, s).
PROGRESS_EVERY = 1.0
# Points that did not run, listed with their reasons at the end of a sweep.
REFUSED_SHOWN = 5


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Declare the options of ``sweep``."""
    parser.add_argument('spec', metavar='SPEC.yaml',
                        help='sweep specification: a file, or the name of a shipped one '
                             '(rigid_area_small, adaptive_design, ...: config/sweeps/ of the '
                             'installed package)')
    parser.add_argument('--out', required=True, metavar='FILE.csv',
                        help='one row per grasp; an existing file is resumed (its points are '
                             'not run again, unless made with other engine/design settings)')
    parser.add_argument('--workers', type=int, default=0,
                        help='local processes (default: the CPU count; 1: in this process)')
    parser.add_argument('--scheduler', default=None, metavar='ADDRESS',
                        help='run on the Dask distributed cluster at tcp://host:port instead')
    parser.add_argument('--plot', default=None, metavar='FILE.png',
                        help='write heat maps (one panel per part and scheme) of the sweep')
    parser.add_argument('--x', default=None, help="the plot's horizontal parameter "
                                                  "(default: the spec's plot.x)")
    parser.add_argument('--y', default=None, help="the plot's vertical parameter "
                                                  "(default: the spec's plot.y)")
    parser.add_argument('--metric', default=None, choices=('location_time', 'success'),
                        help="what the plot shows (default: the spec's plot.metric, else "
                             'location_time)')


class _Progress:
    """Points done / total, rate and ETA on stderr, at most once a second and at the end."""

    def __init__(self) -> None:
        self._last = -math.inf
        self._first = None

    def __call__(self, done: int, total: int, elapsed: float, _row: dict) -> None:
        if self._first is None:
            self._first = done - 1
        new = done - self._first
        if elapsed - self._last < PROGRESS_EVERY and done < total:
            return
        self._last = elapsed
        rate = new / elapsed if elapsed > 0 else 0.0
        eta = (total - done) / rate if rate > 0 else math.inf
        eta_text = f'{eta:.0f} s' if math.isfinite(eta) else '?'
        sys.stderr.write(f'sweep: {done}/{total} points, {rate:.2f} points/s, ETA {eta_text}\n')
        sys.stderr.flush()


def spec_file(given: str) -> Path:
    """Return the specification file: the path given, else a shipped spec of that name."""
    path = Path(given)
    if path.is_file() or os.sep in given:
        return path
    try:
        return sweep_spec_path(given)
    except FileNotFoundError:
        raise CliError(f'{given}: no such file, nor a shipped sweep specification') from None


def run(args: argparse.Namespace) -> int:
    """Run the sweep; 0 when every point ran (1: a point did not; 2: nothing ran)."""
    # Imported here: the other commands need no simulation.
    from adaptive_gripper.plots import sweep as sweep_plot
    from adaptive_gripper.experiments.sweep import run_sweep
    from adaptive_gripper.experiments.sweep_spec import expand, load_spec, SpecError
    if args.workers < 0:
        raise CliError(f'--workers must be at least 1, got {args.workers}')
    workers = args.workers or os.cpu_count() or 1
    check_output_file(args.plot, '--plot', '.png')
    folder = Path(args.out).parent
    if not folder.is_dir():
        raise CliError(f'--out {args.out!r}: no folder {folder}')
    try:
        spec = load_spec(spec_file(args.spec))
        plot = spec['plot']
        x, y = args.x or plot.get('x'), args.y or plot.get('y')
        metric = args.metric or plot.get('metric', 'location_time')
        if args.plot and not (x and y):
            raise CliError('--plot needs --x and --y (or plot: {x, y} in the specification)')
        start = time.perf_counter()
        total = len(expand(spec))
        rows = run_sweep(spec, args.out, workers=workers, scheduler=args.scheduler,
                         progress=_Progress())
    except SpecError as exc:
        raise CliError(str(exc)) from None
    elapsed = time.perf_counter() - start
    located = sum(str(row['success']) in ('True', 'true') for row in rows)
    engine = f'Dask at {args.scheduler}' if args.scheduler else f'{workers} local worker(s)'
    print(f'{len(rows)} of {total} points in {args.out} ({located} located); {elapsed:.1f} s '
          f'on {engine}')
    # A point the simulation refused while running (a placement beyond the jaws' reach, say)
    # did not run: its reason, which the CSV has no column for, goes to stderr.
    refused = [row for row in rows if row.get('error') == 'invalid']
    for row in refused[:REFUSED_SHOWN]:
        sys.stderr.write(f"sweep: point {row['index']} did not run: "
                         f"{row.get('message') or 'refused by the simulation (see a rerun)'}\n")
    if len(refused) > REFUSED_SHOWN:
        sys.stderr.write(f'sweep: ... and {len(refused) - REFUSED_SHOWN} more points did not '
                         'run\n')
    if args.plot:
        table = sweep_plot.read_csv(args.out)
        baseline = plot.get('baseline')
        png = sweep_plot.plot_sweep(table, args.plot, x, y, metric,
                                    baseline=tuple(baseline) if baseline else None,
                                    title=str(spec.get('description', '')))
        best = sweep_plot.optimum(table, x, y)
        if best is not None:
            print(f'optimum of the mean location time: {x} = {best.x:g}, {y} = {best.y:g}: '
                  f'{best.mean_time:.3f} s over {best.points} points')
        print(f'plot: {png}')
    return 0 if len(rows) == total and not refused else 1
