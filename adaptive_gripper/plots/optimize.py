"""The design optimisation's pictures and report: history, Pareto front, best against shipped."""

import math
from pathlib import Path
from typing import Any

from adaptive_gripper.experiments.optimize import envelope_width
from adaptive_gripper.experiments.optimize_spec import OBJECTIVES, shipped_value
from adaptive_gripper.plots import figures

#: Axis labels of the objectives.
LABELS = {'mean_time': 'mean location time, s', 'worst_time': 'worst location time, s',
          'envelope_width': 'envelope width, m'}


def plot_history(path: Path, spec: dict, trials: list, directions: list[str]) -> Path:
    """Draw each trial's first objective and the best feasible value so far; return the file."""
    name = spec['objectives'][0]
    fig, axes = figures.subplots(figsize=(7.0, 4.0))
    feasible = [t for t in trials if t.feasible]
    other = [t for t in trials if not t.feasible]
    axes.plot([t.number for t in feasible], [t.objectives[0] for t in feasible], 'o',
              color='tab:blue', label='feasible (every grasp located, none stalled)')
    axes.plot([t.number for t in other], [t.objectives[0] for t in other], 'x', color='0.5',
              label='infeasible (value told: a failed grasp counts as the time limit)')
    sign = 1.0 if directions[0] == 'minimize' else -1.0
    best, xs, ys = math.inf, [], []
    for t in trials:
        if t.feasible and sign * t.objectives[0] < best:
            best = sign * t.objectives[0]
        if math.isfinite(best):
            xs.append(t.number)
            ys.append(sign * best)
    axes.step(xs, ys, where='post', color='tab:red', label='best feasible so far')
    axes.set_xlabel('trial')
    axes.set_ylabel(LABELS[name] + ' (tuning placements)')
    axes.set_title(f'optimisation history: {spec.get("description") or name}', fontsize=9)
    axes.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    return path


def plot_pareto(path: Path, spec: dict, outcome: Any, directions: list[str]) -> Path:
    """
    Draw the trials in the plane of two objectives with the Pareto front; return the file.

    With one objective the plane is the measured mean and worst location time.
    """
    fig, axes = figures.subplots(figsize=(6.0, 4.5))
    if len(spec['objectives']) >= 2:
        names = spec['objectives'][:2]

        def point(t: Any) -> tuple:
            return t.objectives[0], t.objectives[1]
    else:
        names = ['mean_time', 'worst_time']

        def point(t: Any) -> tuple:
            return t.tuning.mean_time, t.tuning.worst_time
    front = {t.number for t in outcome.front}
    groups = (('infeasible', [t for t in outcome.trials if not t.feasible], 'x', '0.6'),
              ('feasible', [t for t in outcome.trials if t.feasible and t.number not in front],
               'o', 'tab:blue'),
              ('Pareto front', [t for t in outcome.trials if t.number in front], 'D',
               'tab:red'))
    for label, members, marker, colour in groups:
        pts = [point(t) for t in members]
        pts = [p for p in pts if all(math.isfinite(v) for v in p)]
        axes.plot([p[0] for p in pts], [p[1] for p in pts], marker, color=colour,
                  linestyle='none', label=label)
    shipped = outcome.final.get('shipped', {})
    if shipped.get('problem', 'none') is None:
        measured = {'mean_time': shipped['tuning'].mean_time,
                    'worst_time': shipped['tuning'].worst_time,
                    'envelope_width': shipped['width']}
        axes.plot([measured[names[0]]], [measured[names[1]]], '*', color='black', markersize=12,
                  linestyle='none', label=f'shipped ({shipped["tuning"].located}/'
                  f'{shipped["tuning"].grasps} located)')
    if outcome.best is not None:
        x, y = point(outcome.best)
        axes.annotate(f'best: trial {outcome.best.number}', (x, y), textcoords='offset points',
                      xytext=(8, 8), fontsize=8)
    axes.set_xlabel(LABELS[names[0]])
    axes.set_ylabel(LABELS[names[1]])
    axes.set_title('trials on the tuning placements (the front: feasible, not dominated in '
                   + ' and '.join(spec['objectives']) + ')', fontsize=8)
    axes.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    return path


def _s(value: float) -> str:
    return '-' if value is None or not math.isfinite(value) else f'{value:.3f}'


def _summary(e: Any) -> str:
    return (f'{_s(e.mean_time)} | {_s(e.worst_time)} | {e.located}/{e.grasps} | {e.stalled}')


def _table1(rows: list, part: str, scheme: str) -> str:
    found = [r for r in rows if r['part'] == part and r['scheme'] == scheme]
    if not found:
        return '-'
    row = found[0]
    if row['success'] and row['truth_on_stop']:
        return f'{float(row["location_time"]):.3f}'
    return f'not located ({row["error"]})'


def _widths(rows: list) -> dict:
    keys = sorted({(r['part'], r['scheme']) for r in rows})
    return {key: envelope_width([r for r in rows if (r['part'], r['scheme']) == key])
            for key in keys}


def report(spec: dict, outcome: Any) -> str:
    """Write the run's report in Markdown: the best design beside the shipped one."""
    lines = [f'# Design optimisation: {spec.get("description") or spec.get("_source", "")}', '',
             f'Specification `{spec.get("_source", "")}`, seed {spec["seed"]}, '
             f'{len(outcome.trials)} trials in generations of {spec["batch"]}, objectives '
             f'{", ".join(spec["objectives"])}; {outcome.grasps_run} grasps run here, '
             f'{outcome.grasps_loaded} taken from the record, on {outcome.engine}.', '',
             f'{sum(t.feasible for t in outcome.trials)} of {len(outcome.trials)} trials '
             'feasible (the linkage assembles over the stroke, every grasp of the tuning '
             'placements located, none stalled); '
             f'{sum(t.problem is not None for t in outcome.trials)} did not assemble; '
             f'Pareto front: trials {", ".join(str(t.number) for t in outcome.front) or "none"}.',
             '']
    best = outcome.best
    if best is None:
        lines += ['**No feasible design was found**: no best design, no best_design.yaml.', '']
    lines += ['## Variables', '', '| variable | low | high | shipped | best |',
              '|---|---|---|---|---|']
    for v in spec['variables']:
        chosen = f'{best.values[v.name]:.5g}' if best is not None else '-'
        lines.append(f'| `{v.name}` | {v.low:g} | {v.high:g} | '
                     f'{shipped_value(v.name, spec["_base"]):.5g} | {chosen} |')
    final = outcome.final
    lines += ['', '## Best against shipped', '',
              'Location times over the family and both schemes; a grasp counts only when '
              "located by the success rule (and on S by the simulator's truth).", '',
              '| set | design | mean, s | worst, s | located | stalled |',
              '|---|---|---|---|---|---|']
    sets = [('tuning', 'tuning placements'), ('held_out', 'held-out placements')]
    if spec.get('robustness'):
        sets.append(('robustness', 'beyond the envelope (robustness)'))
    for key, title in sets:
        for name in ('shipped', 'best'):
            if name in final and final[name]['problem'] is None and key in final[name]:
                lines.append(f'| {title} | {name} | {_summary(final[name][key])} |')
    for name, result in final.items():
        if result['problem'] is not None:
            lines += ['', f'The {name} design cannot be compared: {result["problem"]}.']
    if all(final.get(name, {}).get('problem', '') is None for name in ('best', 'shipped')):
        s, b = final['shipped']['held_out'], final['best']['held_out']
        if math.isfinite(s.mean_time) and math.isfinite(b.mean_time):
            change = 100 * (1 - b.mean_time / s.mean_time)
            lines += ['', "On the held-out placements the best design's mean location time "
                      f'is {abs(change):.1f} % {"lower" if change >= 0 else "higher"} than the '
                      f"shipped design's ({b.located}/{b.grasps} located against "
                      f'{s.located}/{s.grasps}).']
        if 'robustness' in final['best'] and 'robustness' in final['shipped']:
            s, b = final['shipped']['robustness'], final['best']['robustness']
            lines += ['', 'Beyond the envelope (the robustness placements, not a target): '
                      f'{b.located}/{b.grasps} located for the best design, {s.located}/'
                      f'{s.grasps} for the shipped; failures of the best: '
                      + ('; '.join(b.failures) or 'none') + '.']
    lines += ['', f'## Table I (a = {spec["table1"]["offset"] * 1e3:g} mm), location time, s',
              '', '| part | shipped, basic | best, basic | shipped, joint B fixed | '
              'best, joint B fixed |', '|---|---|---|---|---|']
    rows = {name: final[name]['rows']['table1'] for name in final
            if final[name]['problem'] is None}
    for part in dict.fromkeys(r['part'] for r in rows.get('shipped', [])):
        cells = [_table1(rows.get(name, []), part, scheme)
                 for scheme in ('basic', 'joint_b_fixed') for name in ('shipped', 'best')]
        lines.append(f'| {part} | ' + ' | '.join(cells) + ' |')
    offsets = sorted({o for o, _ in spec['envelope']})
    lines += ['', '## Envelope', '',
              'The largest gap a up to which every placement of the envelope grid is located '
              f'(gaps {", ".join(f"{o * 1e3:g}" for o in offsets)} mm; turns '
              f'{", ".join(sorted({f"{y:g}" for _, y in spec["envelope"]}))} rad), mm:', '',
              '| part, scheme | shipped | best |', '|---|---|---|']
    widths = {name: _widths(final[name]['rows']['envelope']) for name in rows}
    for key in widths.get('shipped', {}):
        cells = [f'{widths[name][key] * 1e3:g}' if name in widths else '-'
                 for name in ('shipped', 'best')]
        lines.append(f'| {key[0]}, {key[1]} | ' + ' | '.join(cells) + ' |')
    cells = [f'{final[name]["width"] * 1e3:g}' if name in widths else '-'
             for name in ('shipped', 'best')]
    lines.append('| every part and scheme | ' + ' | '.join(cells) + ' |')
    lines += ['', 'Pictures: `history.png` (the first objective per trial), `pareto.png` (the '
              'trials and the Pareto front).', '']
    return '\n'.join(lines)


def write_outputs(folder: Path, spec: dict, outcome: Any) -> None:
    """Write a run's history.png, pareto.png and report.md into its folder."""
    directions = [OBJECTIVES[name] for name in spec['objectives']]
    plot_history(folder / 'history.png', spec, outcome.trials, directions)
    plot_pareto(folder / 'pareto.png', spec, outcome, directions)
    (folder / 'report.md').write_text(report(spec, outcome))
