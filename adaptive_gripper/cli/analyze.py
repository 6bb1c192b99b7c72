"""``adaptive-gripper analyze``: the rigid-jaw analysis of Section 3.1 (adaptivity area)."""

import argparse
from pathlib import Path

from adaptive_gripper.cli.common import CliError, print_json
from adaptive_gripper.theory.rigid_jaw import (analyze, default_params_path, load_params,
                                               RigidJawAnalysis)

HELP = 'rigid-jaw analysis of Section 3.1 (adaptivity area)'

MM = 1000.0

# The values the paper prints for its numerical example (mm, deg), shown beside ours when the
# default design is analysed.
PAPER_VALUES = {
    'alpha_min_deg': 14.6, 'alpha_max_deg': 75.4, 'a_line_intercept': 168.27,
    'a_line_slope': -8.8237, 'R_min': 4.0, 'R_max': 19.1, 'K_int_R': 1.51, 'K_ex_a': 8.0,
}


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add --params, --json and --plot."""
    parser.add_argument('--params', metavar='FILE',
                        help='design YAML (SI: H, b1, c, h, b, e, f1, f2, f3, k_f, k_b, a_max, '
                             "l_min, l_max, R_nom); default: the paper's example")
    parser.add_argument('--json', action='store_true', help='print JSON (the contract keys)')
    parser.add_argument('--plot', metavar='DIR',
                        help='also write Fig. 5 and Fig. 6 as PNG files into DIR')


def report(result: RigidJawAnalysis, with_paper: bool) -> str:
    """Return a readable report in mm and degrees, beside the paper's values if asked."""
    rows = [
        ('alpha_min (14)', 'alpha_min_deg', result.alpha_min_deg, 'deg', 1.0),
        ('alpha_max (14)', 'alpha_max_deg', result.alpha_max_deg, 'deg', 1.0),
        ('line (16): a = i + s R, i', 'a_line_intercept', result.a_line_intercept, 'mm', MM),
        ('line (16): slope s', 'a_line_slope', result.a_line_slope, '', 1.0),
        ('R_min (10), l = l_max', 'R_min', result.R_min, 'mm', MM),
        ('R_max (17) at alpha_min', 'R_max', result.R_max, 'mm', MM),
        ('K_int,R', 'K_int_R', result.K_int_R, '', 1.0),
        ('K_ex,a', 'K_ex_a', result.K_ex_a, '', 1.0),
        ('K_int,l (9)', 'K_int_l', result.K_int_l, '', 1.0),
        ('psi_max, d = 2 R_nom, l_max', 'psi_max_deg', result.psi_max_deg, 'deg', 1.0),
        ('K_ext,psi', 'K_ext_psi', result.K_ext_psi, '', 1.0),
    ]
    header = f'{"quantity":30s} {"this design":>12s} {"unit":4s}'
    lines = ['Rigid non-parallel jaw, Section 3.1', header + ('   paper' if with_paper else '')]
    for label, key, value, unit, scale in rows:
        line = f'{label:30s} {value * scale:12.4f} {unit:4s}'
        if with_paper and key in PAPER_VALUES:
            line += f' {PAPER_VALUES[key]:7g}'
        lines.append(line)
    lines.append('adaptivity area (R, a) in mm:')
    for length, polygon in result.adaptivity_area:
        corners = ', '.join(f'({r * MM:.2f}, {a * MM:.2f})' for r, a in polygon)
        shape = {0: 'empty: the design clamps no cylinder of this length', 3: 'triangle',
                 4: 'quadrangle'}.get(len(polygon), 'polygon')
        lines.append(f'  l = {length * MM:.1f} mm: {shape} {corners}'.rstrip())
    if with_paper:
        lines.append('paper: triangle ABC (l = 35 mm), quadrangle CDEF (l = 40 mm); its line '
                     '168.27 - 8.8237 R carries its rounding of the trigonometric values')
    return '\n'.join(lines)


def run(args: argparse.Namespace) -> int:
    """Analyse the design and print the result (and write the figures with --plot)."""
    if args.plot == '':
        raise CliError('--plot needs a folder name, got an empty one')
    params = load_params(args.params)
    result = analyze(params)
    written = []
    if args.plot is not None:
        # Imported here: matplotlib is slow to import and only the figures need it.
        from adaptive_gripper.theory.plots import plot_figures
        written = plot_figures(params, Path(args.plot))
    if args.json:
        data = result.as_dict()
        if written:
            data['plots'] = [str(path) for path in written]
        print_json(data)
    else:
        default = args.params is None or _same_file(args.params, default_params_path())
        print(report(result, with_paper=default))
        for path in written:
            print(f'wrote {path}')
    return 0


def _same_file(path: str, other: Path) -> bool:
    try:
        return Path(path).resolve() == other.resolve()
    except OSError:
        return False
