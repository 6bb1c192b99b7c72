"""
Every picture of the docs from one command, and the numbers each one shows.

Regenerates, from the code as it is: the theory figures (docs/theory, Fig. 5 and Fig. 6 of the
paper's example and of ``rigid_jaw_large.yaml``), the labelled linkage and the Fig. 10 frames
(docs/sim), the eight Table I timelines (docs/ros/timelines), and the sweep pictures (design
study, working envelope, the step at S by joint B's spring, rigid-jaw area) from their CSVs in
docs/sim (resumed: a sweep runs only the points its CSV lacks, so a first run of the rigid-area
grids takes a while), and the design optimisations' history and Pareto front from their
records in docs/sim/optimize_small and docs/sim/optimize_table1 (resumed the same way). A
row is keyed by the engine and design files' names and by what they hold
(``sweep_spec.settings_digest``): after a change of ``config/sim_*.yaml`` or
``config/design/*.yaml`` a sweep says how many of its rows were made with other settings and
runs their points again; an optimisation record of other settings is not rerun (hours of
trials): a line says so, and its pictures stay as they are until the folder is moved away. The
code is not in the keys: after a change of the simulation or the locator, move the CSVs and
records away first, or the pictures redraw the old rows. It writes
``docs/pictures.json``: per picture, what makes it and the numbers drawn on it.
``test/test_pictures.py`` recomputes those numbers from the code (the grasps in process, the
sweep numbers from the CSVs) and fails when a picture no longer matches: then run this again.

Run: ``.venv/bin/python bench/pictures.py [--only theory sim timelines sweeps optimize]
[--workers N]``.
"""

import argparse
import json
import os
from pathlib import Path
import sys

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / 'docs'
MANIFEST = DOCS / 'pictures.json'
GROUPS = ('theory', 'sim', 'timelines', 'sweeps', 'optimize')
PARTS = ('T1', 'T2', 'C', 'P')
SCHEMES = ('basic', 'joint_b_fixed')


def rounded(value: float) -> float:
    """Return a number as the manifest keeps it (1 ms, 0.1 mm, 0.001 of a fraction)."""
    return round(float(value), 6)


def theory_numbers(params_file: 'str | None') -> dict:
    """Return the numbers Fig. 5 and Fig. 6 show for a rigid-jaw design (its analysis)."""
    from adaptive_gripper.theory.jaw_area import analyze
    from adaptive_gripper.theory.jaw_design import load_params
    data = analyze(load_params(params_file))
    keys = ('alpha_min_deg', 'alpha_max_deg', 'R_min', 'R_max', 'a_line_intercept',
            'a_line_slope')
    values = {key: getattr(data, key) for key in keys}
    return {key: None if value is None else rounded(value) for key, value in values.items()}


def theory() -> dict:
    """Write the theory figures; return their manifest entries."""
    from adaptive_gripper.plots.theory import plot_figures
    from adaptive_gripper.theory.jaw_design import load_params
    entries = {}
    for params_file, folder in ((None, DOCS / 'theory'),
                                (str(DOCS / 'theory' / 'rigid_jaw_large.yaml'),
                                 DOCS / 'theory' / 'rigid_jaw_large')):
        params = load_params(params_file)
        numbers = theory_numbers(params_file)
        source = params_file and str(Path(params_file).relative_to(ROOT))
        for model in ('paper', 'coulomb'):
            for path in plot_figures(params, folder, model):
                entries[str(path.relative_to(ROOT))] = {
                    'made_by': f'adaptive-gripper analyze --model {model} --plot '
                               f'{folder.relative_to(ROOT)}'
                               + (f' --params {source}' if source else ''),
                    'numbers': numbers}
    return entries


def fig10_times() -> dict:
    """Return the location times of the Fig. 10 grasps (C and T2, joint B fixed), s."""
    from adaptive_gripper.parts import preset
    from adaptive_gripper.sim.backend import create_simulation
    from adaptive_gripper.experiments.run import run_grasp
    gripper = create_simulation('adaptive')
    try:
        return {part: rounded(run_grasp(gripper, preset(part), 'joint_b_fixed',
                                        0.03).location_time) for part in ('C', 'T2')}
    finally:
        gripper.close()


def sim() -> dict:
    """Write the linkage and Fig. 10 pictures; return their manifest entries."""
    from adaptive_gripper.plots.mechanism import fig10_picture, linkage_picture
    linkage = linkage_picture(DOCS / 'sim' / 'linkage.png')
    fig10 = fig10_picture(DOCS / 'sim' / 'fig10.png')
    made = 'python -m adaptive_gripper.plots.mechanism docs/sim'
    return {str(linkage.relative_to(ROOT)): {'made_by': made, 'numbers': {}},
            str(fig10.relative_to(ROOT)): {'made_by': made,
                                           'numbers': {'location_time': fig10_times()}}}


def timeline_numbers() -> dict:
    """
    Return each Table I grasp's outcome as its timeline states it (in process).

    A grasp that fails has its error's name and no location time (None, not 0).
    """
    from adaptive_gripper.parts import preset
    from adaptive_gripper.sim.backend import create_simulation
    from adaptive_gripper.experiments.run import run_grasp
    gripper = create_simulation('adaptive')
    numbers = {}
    try:
        for part in PARTS:
            for scheme in SCHEMES:
                run = run_grasp(gripper, preset(part), scheme, 0.03)
                numbers[f'{part}_{scheme}'] = {
                    'success': run.success, 'error': run.error,
                    'location_time': (rounded(run.location_time) if run.success else None),
                    'sim_time': rounded(run.sim_time)}
    finally:
        gripper.close()
    return numbers


def timelines() -> dict:
    """Write the eight Table I timelines with ``simulate --plot``; return their entries."""
    import subprocess
    numbers = timeline_numbers()
    entries = {}
    for part in PARTS:
        for scheme in SCHEMES:
            path = DOCS / 'ros' / 'timelines' / f'{part}_{scheme}.png'
            command = ['simulate', '--part', part, '--scheme', scheme, '--plot',
                       str(path.relative_to(ROOT))]
            subprocess.run([sys.executable, '-m', 'adaptive_gripper.cli.main', *command],
                           check=False, cwd=ROOT, stdout=subprocess.DEVNULL)
            entries[str(path.relative_to(ROOT))] = {
                'made_by': 'adaptive-gripper ' + ' '.join(command),
                'numbers': numbers[f'{part}_{scheme}']}
    return entries


def sweep_numbers(csv: Path) -> dict:
    """Return what a sweep picture shows: grasps and located ones per part and scheme."""
    from adaptive_gripper.plots.sweep import read_csv
    rows = read_csv(csv)
    counts: dict = {}
    for row in rows:
        key = f'{row["part"]} {row["scheme"]}'
        done, located = counts.get(key, (0, 0))
        counts[key] = (done + 1, located + bool(row['success']))
    return {'grasps': len(rows), 'located': sum(bool(row['success']) for row in rows),
            'per_panel': {key: list(value) for key, value in sorted(counts.items())}}


def stop_signal_numbers(csv: Path) -> dict:
    """
    Return what the stop-signal picture shows: per part the least step at S, mA.

    Over the designs where the part reached S; ``never_on_s``: the designs where it did not.
    """
    from adaptive_gripper.plots.sweep import read_csv
    rows = read_csv(csv)
    least: dict = {}
    never: dict = {}
    for row in rows:
        part, rise = row['part'], row['stop_rise']
        if rise is None:
            never[part] = never.get(part, 0) + 1
        else:
            least[part] = min(least.get(part, rise * 1e3), rounded(rise * 1e3))
    return {'grasps': len(rows), 'least_rise_ma': dict(sorted(least.items())),
            'never_on_s': dict(sorted(never.items()))}


def rigid_numbers(csv: Path, spec_file: Path) -> dict:
    """Return what a rigid-area picture shows: its agreements, from the sweep's CSV."""
    from adaptive_gripper.experiments.sweep_spec import load_spec
    from adaptive_gripper.experiments.rigid_area import run_spec
    summary = run_spec(load_spec(spec_file), out=csv).summary()
    return {key: (rounded(summary[key]) if summary[key] == summary[key] else None)
            for key in ('agreement_coulomb', 'agreement', 'agreement_right_coulomb',
                        'agreement_right_paper')} | sweep_numbers(csv)


def sweeps(workers: int) -> dict:
    """Run (resume) the sweeps behind the docs' sweep pictures and draw them."""
    import subprocess

    from adaptive_gripper.experiments.rigid_area import run_spec
    from adaptive_gripper.experiments.sweep_spec import load_spec
    from adaptive_gripper.plots.rigid_area import (AGREEMENT_FILE, plot_agreement,
                                                   plot_location_times, TIMES_FILE)
    entries = {}
    for script, pictures, csv in (('design_study', ['design_study.png'], 'design_study.csv'),
                                  ('envelope', ['envelope.png'], 'envelope.csv')):
        subprocess.run([sys.executable, str(ROOT / 'bench' / f'{script}.py'), '--workers',
                        str(workers)], check=True, cwd=ROOT, stdout=subprocess.DEVNULL)
        for picture in pictures:
            entries[f'docs/sim/{picture}'] = {'made_by': f'python bench/{script}.py',
                                              'numbers': sweep_numbers(DOCS / 'sim' / csv)}
    subprocess.run([sys.executable, str(ROOT / 'bench' / 'stop_signal.py'), '--workers',
                    str(workers)], check=True, cwd=ROOT, stdout=subprocess.DEVNULL)
    entries['docs/sim/stop_signal.png'] = {
        'made_by': 'python bench/stop_signal.py',
        'numbers': stop_signal_numbers(DOCS / 'sim' / 'stop_signal.csv')}
    for suffix in ('', '_psi_max', '_yaw15'):
        spec_file = ROOT / 'config' / 'sweeps' / f'rigid_area{suffix}.yaml'
        csv = DOCS / 'sim' / f'rigid_area{suffix}.csv'
        result = run_spec(load_spec(spec_file), out=csv, workers=workers)
        agreement = DOCS / 'sim' / AGREEMENT_FILE.replace('.png', f'{suffix}.png')
        plot_agreement(result, agreement)
        written = [agreement]
        if not suffix:
            written.append(plot_location_times(result, DOCS / 'sim' / TIMES_FILE))
        for path in written:
            entries[str(path.relative_to(ROOT))] = {
                'made_by': f'python bench/sweep_rigid_area.py --spec '
                           f'{spec_file.relative_to(ROOT)} --csv {csv.relative_to(ROOT)}',
                'numbers': rigid_numbers(csv, spec_file)}
    return entries


def optimize_numbers(trials_csv: Path) -> dict:
    """Return what the optimisation's pictures show: trials, feasible ones, the best, the front."""
    import csv
    with open(trials_csv, newline='') as stream:
        rows = list(csv.DictReader(stream))
    feasible = [row for row in rows if row['feasible'] == 'true']
    best = min(feasible, key=lambda row: float(row['objective_mean_time']))
    return {'trials': len(rows), 'feasible': len(feasible), 'best_trial': int(best['trial']),
            'best_mean_time': rounded(float(best['objective_mean_time'])),
            'pareto': [int(row['trial']) for row in rows if row['pareto'] == 'true']}


#: The design optimisations of docs/sim/optimize.md: (specification, record folder).
OPTIMISATIONS = (('config/optimize/small.yaml', 'docs/sim/optimize_small'),
                 ('config/optimize/table1_held.yaml', 'docs/sim/optimize_table1'))


def optimize(workers: int) -> dict:
    """Run (resume) the design optimisations of docs/sim/optimize.md and draw them."""
    import subprocess
    from adaptive_gripper.experiments.optimize_spec import load_spec
    entries = {}
    for spec, out in OPTIMISATIONS:
        marker = ROOT / out / 'study.json'
        identity = load_spec(ROOT / spec)['identity']
        if marker.exists() and json.loads(marker.read_text()).get('identity') != identity:
            print(f'{out} was made with another specification or other engine/design settings: '
                  f'not rerun (move it away to run {spec} again); its pictures are kept',
                  file=sys.stderr, flush=True)
            continue
        subprocess.run([sys.executable, '-m', 'adaptive_gripper.cli.main', 'optimize', spec,
                        '--out', out, '--workers', str(workers)], check=True, cwd=ROOT,
                       stdout=subprocess.DEVNULL)
        numbers = optimize_numbers(ROOT / out / 'trials.csv')
        made_by = f'adaptive-gripper optimize {spec} --out {out}'
        entries.update({f'{out}/{name}.png': {'made_by': made_by, 'numbers': numbers}
                        for name in ('history', 'pareto')})
    return entries


def main() -> int:
    """Regenerate the pictures asked for and update the manifest."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[1])
    parser.add_argument('--only', nargs='+', choices=GROUPS, default=list(GROUPS),
                        help='which pictures (default: all)')
    parser.add_argument('--workers', type=int, default=os.cpu_count() or 1)
    args = parser.parse_args()
    manifest = json.loads(MANIFEST.read_text()) if MANIFEST.exists() else {}
    makers = {'theory': theory, 'sim': sim, 'timelines': timelines,
              'sweeps': lambda: sweeps(args.workers),
              'optimize': lambda: optimize(args.workers)}
    for group in args.only:
        written = makers[group]()
        manifest.update(written)
        for path in written:
            print(path)
    MANIFEST.write_text(json.dumps(dict(sorted(manifest.items())), indent=1) + '\n')
    print(MANIFEST)
    return 0


if __name__ == '__main__':
    sys.exit(main())
