"""
Design optimisation specifications and the designs they describe (pure: no pybullet, no optuna).

An optimisation specification (YAML, ``config/optimize/*.yaml``) names the free design
variables with their bounds, the part family, the schemes, the placements a design is tuned on
and the held-out ones it is judged on, and the objectives. :func:`load_spec` checks it (an
:class:`OptimizeError` names the entry at fault); :func:`design_setup` turns a design (variable
name -> value) into what a simulation needs, and :func:`assembly` says whether its linkage
assembles over the whole stroke. Running the study is :mod:`adaptive_gripper.sim.optimize`.

Variables (SI units):

- every parameter a sweep can set (:mod:`adaptive_gripper.sim.sweep_spec`) except the
  placement and the part's size: ``linkage.crank_scale``, ``drive.voltage``,
  ``motor.gear_ratio``, ``sim.linkage.springs.joint_b.stiffness`` (the spring at B, on link 9),
  ``sim.linkage.springs.joint_f.stiffness`` (the spring at F, on link 8's pin), ...;
- the lengths of the class-IV group's links, m (:data:`LINKS`): ``linkage.link_4`` |EG|,
  ``linkage.link_5`` |EF|, ``linkage.link_6`` |GH|, ``linkage.link_7`` |FH|, ``linkage.link_8``
  |QF|, ``linkage.link_9`` |BE|. The open pose is rebuilt from pin E outward, each link keeping
  its direction in the shipped open pose: B, F and G at their lengths from E, Q at link 8's from
  F, and H where links 6 and 7 meet (the intersection nearest the shipped H; none: the design
  does not assemble). The rubber plate moves rigidly with link 6;
- ``linkage.link_8_share``: link 8's length |QF| as a share of the crank's |OE| (after
  ``linkage.crank_scale``; the shipped design: 1). At 1 the loop O-E-F-Q stays the
  parallelogram of the shipped design whatever the crank's and link 5's lengths, so the group
  translates without turning; an absolute ``linkage.link_8`` that differs from |OE| by a few
  per cent locks the loop within the stroke (links 5 and 8 stop meeting). Not with
  ``linkage.link_8``;
- ``linkage.stop_x``: the basing stop S moved along the guide toward the linkage by this much,
  m (the linkage and its plate move by as much toward -X in the frame whose origin is S).
"""

from dataclasses import dataclass
import json
import math
from pathlib import Path
from typing import Any

from adaptive_gripper.control.grasp import SCHEMES
from adaptive_gripper.documents import read_document
from adaptive_gripper.experiments.sweep_spec import load_spec as load_sweep_spec, SpecError
from adaptive_gripper.hardware.design import check_design, DESIGN_SCHEMA, load_config
from adaptive_gripper.locating.linkage import circles_meet, turn
import numpy as np

#: The link lengths a specification may set: name -> (start pin, end pin) of the link.
LINKS = {'linkage.link_4': ('E', 'G'), 'linkage.link_5': ('E', 'F'),
         'linkage.link_6': ('G', 'H'), 'linkage.link_7': ('F', 'H'),
         'linkage.link_8': ('F', 'Q'), 'linkage.link_9': ('E', 'B')}
#: Link 8's length as a share of the crank's |OE| (the parallelogram O-E-F-Q at 1).
LINK_8_SHARE = 'linkage.link_8_share'
#: Variables of this module (the others are the sweep engine's parameters).
OWN_VARIABLES = tuple(LINKS) + (LINK_8_SHARE, 'linkage.stop_x')
#: Objectives: name -> direction.
OBJECTIVES = {'mean_time': 'minimize', 'worst_time': 'minimize',
              'envelope_width': 'maximize'}
#: Top-level keys a specification may have.
SPEC_KEYS = {'description', 'design', 'config', 'design_file', 'seed', 'trials', 'batch',
             'sampler', 'variables', 'fixed', 'family', 'schemes', 'placements', 'held_out',
             'objectives', 'envelope', 'table1', 'start_from_shipped', 'robustness'}
SAMPLERS = ('auto', 'tpe', 'nsga2', 'random')
#: Sweep names that are placements or the part, not the design.
_NOT_DESIGN = ('offset', 'yaw', 'part.radius', 'part.length')
#: Designs drawn to find out whether the bounds hold any linkage that assembles.
FEASIBILITY_DRAWS = 256
#: Motor angles (and spring angles) at which the assembly is checked over the stroke.
STROKE_SAMPLES = 61


class OptimizeError(SpecError):
    """An optimisation specification that cannot be run; the message names the entry."""


# --- designs ------------------------------------------------------------------------------------

def _unit(vector: np.ndarray, where: str) -> np.ndarray:
    norm = float(np.hypot(*vector))
    if norm == 0.0:
        raise ValueError(f'{where}: the shipped link has no length')
    return vector / norm


def _angle(vector: np.ndarray) -> float:
    return math.atan2(float(vector[1]), float(vector[0]))


def set_links(sim: dict, values: dict) -> 'str | None':
    """
    Apply this module's variables to a simulation configuration (in place).

    :param sim: an adaptive design's configuration (as :func:`load_config` returns it)
    :param values: variable name -> value; names not of :data:`OWN_VARIABLES` are ignored
    :return: None, or why the open pose cannot be built (links 6 and 7 do not meet)
    """
    if not any(name in values for name in OWN_VARIABLES):
        return None
    linkage = sim['linkage']
    points = {k: np.asarray(v, dtype=float) for k, v in linkage['points'].items()}
    pad = np.asarray(linkage['pad'], dtype=float)
    old = {k: v.copy() for k, v in points.items()}
    lengths = {name: float(np.hypot(*(points[b] - points[a]))) for name, (a, b) in LINKS.items()}
    lengths.update({k: float(v) for k, v in values.items() if k in LINKS})
    if LINK_8_SHARE in values:
        if 'linkage.link_8' in values:
            return f'{LINK_8_SHARE} and linkage.link_8 both set the length of link 8: give one'
        lengths['linkage.link_8'] = float(values[LINK_8_SHARE]) * float(
            np.hypot(*(points['E'] - points['O'])))
    for name, length in lengths.items():
        if not length > 0:
            return f'{name} must be longer than 0, got {length:g} m'
    e = points['E']
    for name in ('linkage.link_9', 'linkage.link_5', 'linkage.link_4'):
        start, end = LINKS[name]
        points[end] = e + lengths[name] * _unit(old[end] - e, name)
    link_8 = _unit(old['Q'] - old['F'], 'linkage.link_8')
    points['Q'] = points['F'] + lengths['linkage.link_8'] * link_8
    old_g, old_h = old['G'], old['H']
    group = ('linkage.link_4', 'linkage.link_5', 'linkage.link_6', 'linkage.link_7')
    h = old_h if not any(name in values for name in group) else circles_meet(
        points['F'], lengths['linkage.link_7'], points['G'], lengths['linkage.link_6'],
        old_h + (points['G'] - old_g))
    if h is None:
        return ('links 6 and 7 do not meet: no open pose (|FG| = '
                f'{float(np.hypot(*(points["G"] - points["F"]))) * 1e3:.1f} mm, links 6 + 7 = '
                f'{(lengths["linkage.link_6"] + lengths["linkage.link_7"]) * 1e3:.1f} mm)')
    points['H'] = h
    # The plate is part of link 6: it follows the rigid motion of G-H.
    angle = _angle(old_h - old_g) - _angle(points['H'] - points['G'])
    pad = points['G'] + turn(angle, pad - old_g)
    shift = float(values.get('linkage.stop_x', 0.0))
    for name in points:
        points[name] = points[name] - np.array([shift, 0.0])
    pad = pad - np.array([shift, 0.0])
    linkage['points'] = {k: [float(v[0]), float(v[1])] for k, v in points.items()}
    linkage['pad'] = [[float(v) for v in row] for row in pad]
    return None


def assembly(sim: dict, schemes: 'list[str] | tuple[str, ...]' = tuple(SCHEMES)) -> 'str | None':
    """
    Say whether an adaptive linkage assembles over its whole stroke.

    Checked at :data:`STROKE_SAMPLES` motor angles over ``motor_range``: pin F must close the
    loop O-B-E-F-Q (links 5 and 8 meet) with joint B locked on its upper end stop (the
    joint_b_fixed scheme), and, with joint B free (basic), at one at least of as many angles of
    joint B over its spring's range; and at as many angles of joint F over its spring's
    range, pin G must close the contour 4-5-6-7 (links 4 and 6 meet). Every link must be at
    least 1 mm long.

    :param sim: the configuration (points in the open pose, ``motor_range``, ``springs``)
    :param schemes: the schemes the design is used with
    :return: None when it assembles everywhere, else the first place where it does not
    """
    linkage = sim['linkage']
    p = {k: np.asarray(v, dtype=float) for k, v in linkage['points'].items()}
    length = {name: float(np.hypot(*(p[b] - p[a]))) for name, (a, b) in LINKS.items()}
    length['crank OB'] = float(np.hypot(*(p['B'] - p['O'])))
    for name, value in length.items():
        if value < 1e-3:
            return f'{name.removeprefix("linkage.")} is {value * 1e3:.2f} mm long'
    low, high = (float(v) for v in linkage['motor_range'])
    b_low, b_high = (float(v) for v in linkage['springs']['joint_b']['range'])
    r5, r8 = length['linkage.link_5'], length['linkage.link_8']

    def closes(theta: float, beta: float) -> bool:
        pin_b = p['O'] + turn(theta, p['B'] - p['O'])
        pin_e = pin_b + turn(theta + beta, p['E'] - p['B'])
        d = float(np.hypot(*(pin_e - p['Q'])))
        return abs(r5 - r8) <= d <= r5 + r8

    free = np.linspace(b_low, b_high, STROKE_SAMPLES)
    for theta in np.linspace(low, high, STROKE_SAMPLES):
        if 'joint_b_fixed' in schemes and not closes(theta, b_high):
            return (f'with joint B locked, links 5 and 8 do not meet at motor angle '
                    f'{theta:.3f} rad')
        if 'basic' in schemes and not any(closes(theta, beta) for beta in free):
            return (f'links 5 and 8 meet at no angle of joint B at motor angle {theta:.3f} '
                    'rad')
    f_low, f_high = (float(v) for v in linkage['springs']['joint_f']['range'])
    r4, r6 = length['linkage.link_4'], length['linkage.link_6']
    for phi in np.linspace(f_low, f_high, STROKE_SAMPLES):
        pin_h = p['F'] + turn(phi, p['H'] - p['F'])
        d = float(np.hypot(*(pin_h - p['E'])))
        if d > r4 + r6 or d < abs(r4 - r6):
            return f'links 4 and 6 do not meet at joint F {phi:.3f} rad (|EH| = {d * 1e3:.1f} mm)'
    return None


def design_setup(values: dict, base: dict,
                 fixed: 'dict | None' = None) -> tuple[dict, 'str | None']:
    """
    Resolve a design into what a simulation needs.

    :param values: variable name -> value (the design)
    :param base: the base simulation configuration (as :func:`load_config` returns it)
    :param fixed: sweep parameters held at one value (``grasp.timeout``, ...), or None
    :return: (``setup`` as :func:`adaptive_gripper.sim.sweep.point_setup` returns it, None or
        the reason the open pose cannot be built)
    """
    from adaptive_gripper.experiments.sweep import point_setup
    sweep_values = {k: v for k, v in {**(fixed or {}), **values}.items()
                    if k not in OWN_VARIABLES}
    setup = point_setup({'parameters': sweep_values}, base)
    problem = set_links(setup['sim'], values)
    return setup, problem


def shipped_value(name: str, base: dict) -> float:
    """
    Return a variable's value in the base design (what a design without it has).

    :param name: a variable of a specification
    :param base: the base simulation configuration
    """
    from adaptive_gripper.experiments.sweep import point_setup
    if name in LINKS:
        start, end = LINKS[name]
        points = {k: np.asarray(v, dtype=float) for k, v in base['linkage']['points'].items()}
        return float(np.hypot(*(points[end] - points[start])))
    if name == 'linkage.stop_x':
        return 0.0
    if name == LINK_8_SHARE:
        points = {k: np.asarray(v, dtype=float) for k, v in base['linkage']['points'].items()}
        return float(np.hypot(*(points['F'] - points['Q']))
                     / np.hypot(*(points['E'] - points['O'])))
    if name == 'linkage.crank_scale':
        return 1.0
    setup = point_setup({'parameters': {}}, base)
    space, _, rest = name.partition('.')
    if space == 'sim':
        from adaptive_gripper.experiments.sweep_spec import path_in
        container, key = path_in(setup['sim'], rest.split('.'), name)
        return float(container[key])
    if space == 'motor':
        return float(setup['motor'][rest])
    if name == 'drive.voltage':
        return float(setup['motor']['supply_voltage'])
    raise ValueError(f'{name}: not a design variable')


# --- specification ------------------------------------------------------------------------------

def _number(where: str, value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise OptimizeError(f'{where}: expected a finite number, got {value!r}')
    return float(value)


@dataclass(frozen=True)
class Variable:
    """A free design variable: its name and bounds (``low < high``), the variable's units."""

    name: str
    low: float
    high: float
    log: bool = False


def in_design_file(name: str) -> bool:
    """Whether a parameter is part of the mechanism or its drive (what a design file holds)."""
    space, _, rest = name.partition('.')
    if name in OWN_VARIABLES or name in ('linkage.crank_scale', 'drive.voltage'):
        return True
    if space == 'motor':
        return True
    section, _, key = rest.partition('.')
    if space != 'sim' or section not in DESIGN_SCHEMA['adaptive'] or section == 'drive':
        return False
    return section != 'friction' or key in DESIGN_SCHEMA['adaptive']['friction']


def check_names(names: 'list[str]', design: str, base: dict, family: list,
                where: str = 'variables') -> None:
    """
    Raise OptimizeError unless every name is a parameter this design can set.

    Variables (``where`` 'variables') must also be part of the design (see
    :func:`in_design_file`): the engine's, the driver's and the grasp's settings are fixed.
    """
    for name in names:
        if name in _NOT_DESIGN:
            raise OptimizeError(f'{where}.{name}: a placement or the part, not a design '
                                'variable (placements go in placements: and held_out:)')
        if name in OWN_VARIABLES:
            if design != 'adaptive':
                raise OptimizeError(f'{where}.{name}: only the adaptive design has the linkage')
            continue
        try:
            load_sweep_spec({'design': design, 'parts': family[:1],
                             'parameters': {name: [1.0]}}, base=base)
        except SpecError as exc:
            text = str(exc)
            # A value the sweep refuses (1.0 is only a probe) is not about the name.
            if text.startswith(f'parameters.{name}'):
                raise OptimizeError(f'{where}.' + text.removeprefix('parameters.')) from None
        if where == 'variables' and not in_design_file(name):
            raise OptimizeError(f'{where}.{name}: not part of the design (an engine, driver or '
                                'grasp setting): give it under fixed:')


def _variables(raw: Any, design: str, base: dict, family: list) -> list[Variable]:
    if not isinstance(raw, dict) or not raw:
        raise OptimizeError('variables: expected a mapping of name -> {low, high}, with at '
                            'least one variable')
    variables = []
    for name, bounds in raw.items():
        name = str(name)
        check_names([name], design, base, family)
        where = f'variables.{name}'
        if not isinstance(bounds, dict) or not {'low', 'high'} <= set(bounds) or not set(
                bounds) <= {'low', 'high', 'log'}:
            raise OptimizeError(f'{where}: expected {{low, high}} (and log: true), got {bounds!r}')
        low, high = _number(f'{where}.low', bounds['low']), _number(f'{where}.high',
                                                                    bounds['high'])
        if not low < high:
            raise OptimizeError(f'{where}: empty bounds: low {low:g} must be below high '
                                f'{high:g}')
        log = bool(bounds.get('log', False))
        if log and low <= 0:
            raise OptimizeError(f'{where}: log bounds need low > 0')
        variables.append(Variable(name, low, high, log))
    return variables


def _placements(where: str, raw: Any) -> list[tuple[float, float]]:
    """Return (offset, yaw) pairs: a grid of ``offsets`` x ``yaws`` or seeded ``draws``."""
    if not isinstance(raw, dict):
        raise OptimizeError(f'{where}: expected a mapping (offsets and yaws, or draws)')
    if 'draws' in raw:
        if not set(raw) <= {'draws', 'offset', 'yaw', 'seed'}:
            raise OptimizeError(f'{where}: draws take offset: {{low, high}}, yaw: {{low, high}} '
                                'and seed')
        count, seed = raw['draws'], raw.get('seed', 0)
        for name, value in (('draws', count), ('seed', seed)):
            if isinstance(value, bool) or not isinstance(value, int) or value < (name == 'draws'):
                raise OptimizeError(f'{where}.{name}: expected a non-negative integer, got '
                                    f'{value!r}')
        ranges = []
        for name, default in (('offset', None), ('yaw', {'low': 0.0, 'high': 0.0})):
            bounds = raw.get(name, default)
            if not isinstance(bounds, dict) or set(bounds) != {'low', 'high'}:
                raise OptimizeError(f'{where}.{name}: expected {{low, high}}')
            low, high = (_number(f'{where}.{name}.{k}', bounds[k]) for k in ('low', 'high'))
            if high < low:
                raise OptimizeError(f'{where}.{name}: low must not exceed high')
            ranges.append((low, high))
        rng = np.random.default_rng([seed, 26])
        return [tuple(round(float(rng.uniform(*bounds)), 6) for bounds in ranges)
                for _ in range(count)]
    if not set(raw) <= {'offsets', 'yaws'} or 'offsets' not in raw:
        raise OptimizeError(f'{where}: expected offsets (and yaws), or draws')
    lists = []
    for name in ('offsets', 'yaws'):
        items = raw.get(name, [0.0])
        items = items if isinstance(items, list) else [items]
        if not items:
            raise OptimizeError(f'{where}.{name}: needs at least one value')
        lists.append([_number(f'{where}.{name}', v) for v in items])
    return [(offset, yaw) for offset in lists[0] for yaw in lists[1]]


def read_raw(path: 'str | Path') -> dict:
    """Read a specification file into a mapping (OptimizeError if it cannot be read)."""
    try:
        spec = read_document(Path(path))
    except (OSError, ValueError) as exc:
        raise OptimizeError(f'{path}: {exc}') from None
    if not isinstance(spec, dict):
        raise OptimizeError(f'{path}: expected a mapping')
    return spec


def load_spec(source: 'str | Path | dict', origin: 'str | None' = None) -> dict:
    """
    Read and validate an optimisation specification.

    :param source: a YAML/JSON file or the mapping itself
    :param origin: what to call a mapping in the report (its file, say)
    :return: the specification with defaults: ``design``, ``config``, ``seed``, ``trials``,
        ``batch``, ``sampler``, ``variables`` (list of :class:`Variable`), ``fixed`` (sweep
        name -> value), ``family`` (part mappings), ``schemes``, ``placements`` and
        ``held_out`` ((offset m, yaw rad) pairs), ``robustness`` (pairs, maybe none:
        placements beyond the envelope, where the best and the shipped design are only
        compared), ``objectives`` (names), ``envelope`` (``offsets``, ``yaws``), ``table1``
        (``parts``, ``offset``), ``settings`` (the digest of the engine and design files'
        values, :func:`~adaptive_gripper.experiments.sweep_spec.settings_digest`); ``_base`` is
        the base configuration and ``identity`` the hash of what decides the trials (the
        settings among them: a record made with other engine or design files is refused)
    :raises OptimizeError: naming the entry that is wrong; also when no design within the
        bounds has a linkage that assembles over the stroke
    """
    from adaptive_gripper.experiments.sweep_spec import point_key, settings_digest
    if isinstance(source, dict):
        spec, origin = json.loads(json.dumps(source)), origin or 'specification'
    else:
        spec, origin = read_raw(source), str(source)
    unknown = sorted(set(spec) - SPEC_KEYS)
    if unknown:
        raise OptimizeError(f'unknown key(s) {", ".join(unknown)}: expected '
                            f'{", ".join(sorted(SPEC_KEYS))}')
    design = spec.get('design', 'adaptive')
    if design != 'adaptive':
        raise OptimizeError(f'design: the optimiser designs the adaptive gripper, got {design!r}')
    config_file = spec.get('config') or ''
    design_file = spec.get('design_file') or ''
    try:
        base = load_config(config_file or None, design, design_file or None)
    except (OSError, ValueError) as exc:
        raise OptimizeError(f'config or design_file: {exc}') from None
    for name, default, least in (('seed', 0, 0), ('trials', 16, 1), ('batch', 8, 1)):
        value = spec.get(name, default)
        if isinstance(value, bool) or not isinstance(value, int) or value < least:
            raise OptimizeError(f'{name}: expected an integer >= {least}, got {value!r}')
        spec[name] = value
    sampler = spec.get('sampler', 'auto')
    if sampler not in SAMPLERS:
        raise OptimizeError(f'sampler: expected one of {", ".join(SAMPLERS)}, got {sampler!r}')
    family = spec.get('family', ['T1', 'T2', 'C', 'P'])
    family = family if isinstance(family, list) else [family]
    schemes = spec.get('schemes', ['basic', 'joint_b_fixed'])
    schemes = schemes if isinstance(schemes, list) else [schemes]
    try:
        probe = load_sweep_spec({'design': design, 'parts': family, 'schemes': schemes},
                                base=base)
    except SpecError as exc:
        raise OptimizeError(f'family or schemes: {exc}') from None
    variables = _variables(spec.get('variables'), design, base, probe['parts'])
    fixed = spec.get('fixed') or {}
    if not isinstance(fixed, dict):
        raise OptimizeError('fixed: expected a mapping of name -> value')
    check_names([str(k) for k in fixed], design, base, probe['parts'], 'fixed')
    fixed = {str(k): _number(f'fixed.{k}', v) for k, v in fixed.items()}
    clash = sorted({v.name for v in variables} & set(fixed))
    if clash:
        raise OptimizeError(f'fixed: {", ".join(clash)} is also a variable')
    if {LINK_8_SHARE, 'linkage.link_8'} <= {v.name for v in variables} | set(fixed):
        raise OptimizeError(f'variables: {LINK_8_SHARE} and linkage.link_8 both set the '
                            'length of link 8: give one')
    objectives = spec.get('objectives', ['mean_time'])
    objectives = objectives if isinstance(objectives, list) else [objectives]
    if not objectives or len(set(objectives)) != len(objectives) or not set(
            objectives) <= set(OBJECTIVES):
        raise OptimizeError(f'objectives: expected distinct names of {", ".join(OBJECTIVES)}, '
                            f'got {objectives!r}')
    if sampler == 'tpe' and len(objectives) > 1:
        raise OptimizeError('sampler: tpe here optimises one objective; use nsga2 for several')
    envelope = spec.get('envelope') or {'offsets': [0.01, 0.02, 0.03, 0.04, 0.05]}
    table1 = spec.get('table1') or {}
    if not isinstance(table1, dict) or not set(table1) <= {'parts', 'offset'}:
        raise OptimizeError('table1: expected parts and offset')
    table1 = {'parts': table1.get('parts', ['T1', 'T2', 'C', 'P']),
              'offset': _number('table1.offset', table1.get('offset', 0.03))}
    spec.update(
        design=design, config=config_file, design_file=design_file, sampler=sampler,
        variables=variables, fixed=fixed,
        family=probe['parts'], schemes=probe['schemes'],
        placements=_placements('placements', spec.get('placements', {'offsets': [0.03]})),
        held_out=_placements('held_out', spec.get('held_out', {'offsets': [0.025, 0.035]})),
        robustness=(_placements('robustness', spec['robustness'])
                    if spec.get('robustness') is not None else []),
        objectives=objectives,
        envelope=sorted(_placements('envelope', envelope)), table1=table1, _base=base)
    start = spec.get('start_from_shipped', False)
    if not isinstance(start, bool):
        raise OptimizeError(f'start_from_shipped: expected true or false, got {start!r}')
    if start:
        for v in variables:
            value = shipped_value(v.name, base)
            if not v.low <= value <= v.high:
                raise OptimizeError(f'start_from_shipped: the shipped {v.name} = {value:g} is '
                                    f'outside its bounds [{v.low:g}, {v.high:g}]')
    spec['start_from_shipped'] = start
    spec['description'] = str(spec.get('description', ''))
    spec['_source'] = origin
    overlap = sorted(set(spec['placements']) & set(spec['held_out']))
    if overlap:
        raise OptimizeError(f'held_out: {overlap[0]} is also a tuning placement: held-out '
                            'placements must be new to the optimiser')
    spec['settings'] = settings_digest(base)
    spec['identity'] = point_key({
        'design': design, 'config': config_file, 'design_file': design_file,
        'settings': spec['settings'],
        'seed': spec['seed'], 'batch': spec['batch'],
        'sampler': sampler, 'variables': [vars(v) for v in variables], 'fixed': fixed,
        'family': spec['family'], 'schemes': spec['schemes'], 'placements': spec['placements'],
        'objectives': objectives, **({'start_from_shipped': True} if start else {})})
    _check_some_design_assembles(spec)
    return spec


def _check_some_design_assembles(spec: dict) -> None:
    """Raise OptimizeError when no design drawn within the bounds assembles."""
    rng = np.random.default_rng([spec['seed'], 2626])
    reasons = []
    for k in range(FEASIBILITY_DRAWS):
        if k == 0:
            values = {v.name: (v.low + v.high) / 2 for v in spec['variables']}
        else:
            values = {v.name: float(rng.uniform(v.low, v.high)) for v in spec['variables']}
        try:
            setup, problem = design_setup(values, spec['_base'], spec['fixed'])
        except ValueError as exc:
            problem = str(exc)
        else:
            problem = problem or assembly(setup['sim'], spec['schemes'])
        if problem is None:
            return
        reasons.append(problem)
    raise OptimizeError(f'variables: the linkage assembles for none of {FEASIBILITY_DRAWS} '
                        f'designs drawn within the bounds (e.g. {reasons[0]})')


# --- design files -------------------------------------------------------------------------------

def design_document(setup: dict, where: str = 'design') -> dict:
    """
    Return a design as a design file holds it (checked by hardware.design.check_design).

    :param setup: a design's setup (:func:`design_setup`): the joined configuration and drive
    :param where: the name errors give
    :return: the sections of ``config/design/adaptive.yaml`` (``design``, ``jaw1``, ``reach``,
        ``friction``, ``linkage``, ``drive``), plain YAML-ready values
    :raises ValueError: a value the design file's schema refuses
    """
    sim, schema = setup['sim'], DESIGN_SCHEMA['adaptive']
    data = {key: sim[key] for key in schema if key not in ('friction', 'drive')}
    data['friction'] = {key: sim['friction'][key] for key in schema['friction']}
    data['drive'] = dict(setup['motor'])
    checked = check_design(json.loads(json.dumps(data)), where)
    checked.pop('_source', None)
    return json.loads(json.dumps(checked))
