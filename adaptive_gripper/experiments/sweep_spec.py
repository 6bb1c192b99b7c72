"""
Sweep specifications: load and check one, expand it into points (pure).

A sweep specification (YAML, ``config/sweeps/*.yaml``) names the design and its base
configuration (``config``, an engine file, and ``design_file``, a design file instead of the one
the engine file names: a ``best_design.yaml`` of ``optimize``, say), the parameters to vary (grid
lists, ``{first, last, step}`` ranges, or seeded uniform ``{low, high}`` draws), the parts,
schemes, offsets and yaws. :func:`load_spec` checks it
(a :class:`SpecError` names the key at fault); :func:`expand` turns it into points, each a
self-contained description of one grasp with a stable key of its inputs. Running the points is
:mod:`adaptive_gripper.experiments.sweep`.

A point's key holds the files' names and also what they hold (:func:`settings_digest` of the
configuration loaded): after an edit or an upgrade of an engine or design file, every point is
new, and a resumed sweep runs it again. The code is not in the key.

Parameter names (SI units, the config files' names):

- ``sim.<path>``: a value of the simulation configuration (the engine file
  ``config/sim_<design>.yaml`` and the design file ``config/design/<design>.yaml`` it names, as
  :func:`~adaptive_gripper.hardware.design.load_config` joins them), dotted, list items by
  index: ``sim.linkage.springs.joint_b.stiffness``, ``sim.linkage.points.B.0``,
  ``sim.simulation.solver_iterations``;
- ``motor.<name>``: the design's drive (its DC gearmotor): ``motor.gear_ratio``;
- ``driver.<name>``: the driver's settings (``config/gripper_driver.yaml``):
  ``driver.control_rate``;
- ``grasp.<name>``: the grasp executor (:class:`~adaptive_gripper.control.grasp.GraspConfig`):
  ``grasp.current_limit``, ``grasp.close_voltage``, ``grasp.timeout``;
- ``part.radius``, ``part.length``: the part's size (overrides the spec's part);
- ``offset``, ``yaw``: the part's placement (instead of the spec's lists);
- ``drive.voltage``: the supply voltage and the closing voltage together, V (the drive speed:
  the gearmotor's no-load speed is proportional to it);
- ``linkage.crank_scale``: the adaptive design's crank length |OE| (input link 3 with spring
  link 9, locked) as a factor of the configured one: the motor pivot O and the pivot Q of
  link 8 move along the line E-O, so that the contour 4-5-6-7 and the rubber plate stay where
  they are in the open pose and O-E-F-Q stays a parallelogram;
- ``linkage.b_preload``: the preload of joint B's spring, N m: its torque toward joint B's upper
  end stop while the group rests on it (the spring's rest angle is set to the upper end stop
  plus preload / stiffness, after any ``sim.`` value of the same point; negative: the spring
  pulls the group off the stop, as the shipped one does with -0.025 N m).

Two keys choose what each grasp decides on and records: ``source`` (``contacts``, the default,
or ``model``: the motor alone) and ``measure`` (a list; ``stop_step`` adds the drive current's
change where the part reaches the stop S, by the simulator's truth: columns ``stop_rise``, A,
the mean current from 10 to 40 ms after the part first touches S less its mean over the 90 ms
before it ended 10 ms before, and ``stop_ripple``, A, the standard deviation over those 90 ms;
for validation and design, never read by a source).
"""

from dataclasses import fields
import hashlib
import itertools
import json
import math
from pathlib import Path
from typing import Any

from adaptive_gripper.control.grasp import GraspConfig, SCHEMES
from adaptive_gripper.documents import read_document
from adaptive_gripper.hardware.design import load_config
from adaptive_gripper.hardware.motor import MotorParams
from adaptive_gripper.parts import make_part, PRESETS
from adaptive_gripper.theory.jaw_design import load_params
import numpy as np

#: Columns of every sweep CSV before the parameters' columns.
INPUT_COLUMNS = ('key', 'index', 'design', 'part', 'scheme', 'offset', 'yaw')
#: Columns of every sweep CSV after the parameters' columns (the grasp's outcome).
RESULT_COLUMNS = ('success', 'error', 'error_code', 'location_time', 'sim_time', 'final_rank',
                  'final_stage', 'relocations', 'truth_on_stop', 'truth_gap')
#: Columns the ``stop_step`` measure adds after the result columns.
STOP_STEP_COLUMNS = ('stop_rise', 'stop_ripple')
#: What a specification's ``measure`` may list, and the columns each adds.
MEASURES = {'stop_step': STOP_STEP_COLUMNS}
#: The locating sources a grasp of a sweep may decide on.
SWEEP_SOURCES = ('contacts', 'model')
#: Namespaces of parameter names (see the module's docstring).
NAMESPACES = ('sim', 'motor', 'driver', 'grasp', 'part', 'drive', 'linkage')
#: Top-level keys a specification may have.
SPEC_KEYS = {'design', 'config', 'design_file', 'seed', 'samples', 'parts', 'schemes', 'offsets',
             'yaws', 'parameters', 'plot', 'description', 'source', 'measure'}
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


def path_in(config: dict, path: list[str], where: str) -> tuple[Any, Any]:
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
             'linkage': {'crank_scale', 'b_preload'}}
    if space == 'sim':
        container, key = path_in(config, rest.split('.'), where)
        if isinstance(container[key], (dict, list)):
            raise SpecError(f'{where}: names a section, not a value')
    elif rest not in known[space]:
        raise SpecError(f'{where}: unknown {space} parameter: expected one of '
                        f'{", ".join(sorted(known[space]))}')
    if space == 'linkage' and design != 'adaptive':
        raise SpecError(f'{where}: only the adaptive design has the crank and joint B')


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


#: Keys of a loaded configuration that name files (their contents are in the digest instead).
_FILE_NAMES = ('design_file', 'params_file')


def settings_digest(base: dict) -> str:
    """
    Return 16 hex digits of what a configuration holds, whatever its files are called.

    :param base: a configuration as :func:`load_config` returns it: the engine file's and the
        design file's values; a rigid design's parameter file is read for its values too
    :return: the SHA-1 of the values (sorted keys, floats by their shortest repr), without the
        files' names and paths (``_source``, ``design_file``, ...): the same settings give the
        same digest on every machine, one changed value another
    """
    values = {key: value for key, value in base.items()
              if not key.startswith('_') and key not in _FILE_NAMES}
    if base.get('design') == 'rigid':
        values['params'] = vars(load_params(base.get('params_file') or None))
    return point_key(values)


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
        and ``_settings`` its :func:`settings_digest`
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
    design_file = spec.get('design_file') or ''
    try:
        base = base if base is not None else load_config(config_file or None, design,
                                                         design_file or None)
    except (OSError, ValueError) as exc:
        raise SpecError(f'config or design_file: {exc}') from None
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
    count = _point_count(parameters, samples, parts, schemes, offsets, yaws)
    if count > _MAX_POINTS:
        # Counted before any point is made: a huge grid is refused at once.
        raise SpecError(f'{count} points, more than the {_MAX_POINTS} a sweep may have')
    for k, entry in enumerate(parts):
        try:
            make_part(**part_args(entry, {}))
        except (TypeError, ValueError) as exc:
            if not ({'part.radius', 'part.length'} & set(parameters)):
                raise SpecError(f'parts[{k}]: {exc}') from None
    plot = spec.get('plot') or {}
    if not isinstance(plot, dict) or not set(plot) <= {'x', 'y', 'metric', 'baseline'}:
        raise SpecError('plot: expected a mapping of x, y, metric and baseline ([x, y])')
    source = spec.get('source', 'contacts')
    if source not in SWEEP_SOURCES:
        raise SpecError(f'source: expected {" or ".join(SWEEP_SOURCES)}, got {source!r}')
    if source == 'model' and design != 'adaptive':
        raise SpecError('source: the model source needs the adaptive design')
    measure = spec.get('measure') or []
    measure = measure if isinstance(measure, list) else [measure]
    for name in measure:
        if name not in MEASURES:
            raise SpecError(f'measure: unknown {name!r}: expected {", ".join(MEASURES)}')
    spec.update(design=design, config=config_file, design_file=design_file, seed=seed,
                samples=samples, parts=parts, schemes=schemes, offsets=offsets, yaws=yaws,
                parameters=parameters, plot=plot, source=source,
                measure=[str(name) for name in measure], _settings=settings_digest(base),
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
            make_part(**part_args(point['part'], point['parameters']))
        except (TypeError, ValueError) as exc:
            raise SpecError(f'point {point["index"]} ({point["part_name"]}): {exc}') from None
    return spec


def _point_count(parameters: dict, samples: int, parts: list, schemes: list, offsets: list,
                 yaws: list) -> int:
    """Return how many points :func:`expand` would make (without making them)."""
    count = samples if any(isinstance(v, dict) for v in parameters.values()) else 1
    for values in parameters.values():
        if isinstance(values, list):
            count *= len(values)
    count *= len(parts) * len(schemes)
    count *= 1 if 'offset' in parameters else len(offsets)
    count *= 1 if 'yaw' in parameters else len(yaws)
    return count


def part_args(entry: dict, parameters: dict) -> dict:
    """Return the keyword arguments of ``make_part`` for a part entry and a point's values."""
    args = {key: entry[key] for key in _PART_KEYS if key in entry}
    for key in ('radius', 'length'):
        if f'part.{key}' in parameters:
            args[key] = parameters[f'part.{key}']
    return args


# --- points -------------------------------------------------------------------------------------

def point_key(inputs: dict) -> str:
    """
    Return the stable key of a point's inputs: 16 hex digits of their SHA-1.

    :param inputs: JSON-ready values (design, configuration file and its settings, part,
        scheme, offset, yaw, parameters); floats are hashed by their shortest repr, so a
        rerun finds the same key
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
    :return: one dict per point: ``index``, ``key``, ``design``, ``config``, ``settings``
        (:func:`settings_digest`), ``part`` (its mapping), ``part_name``, ``scheme``,
        ``offset`` (m), ``yaw`` (rad), ``parameters`` (name -> value, spec order)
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
                inputs = {'design': spec['design'], 'config': spec['config'],
                          'settings': spec['_settings'], 'part': part, 'scheme': scheme,
                          'offset': offset, 'yaw': yaw,
                          'parameters': {k: v for k, v in values.items()
                                         if k not in ('offset', 'yaw')}}
                if spec.get('design_file'):
                    # The name, only when given (what the file holds is in the settings).
                    inputs['design_file'] = spec['design_file']
                if spec.get('source', 'contacts') != 'contacts':
                    # Only a source other than the default is an input of its own, so the
                    # points of every contacts sweep keep their keys.
                    inputs['source'] = spec['source']
                point = dict(inputs, index=len(points), key=point_key(inputs),
                             part_name=_part_name(part))
                points.append(point)
                if len(points) > _MAX_POINTS:
                    raise SpecError(f'more than {_MAX_POINTS} points')
    return points


def columns(spec: dict) -> list[str]:
    """Return the CSV header of a specification's sweep."""
    names = [name for name in spec['parameters'] if name not in ('offset', 'yaw')]
    measured = [column for name in spec.get('measure', []) for column in MEASURES[name]]
    return list(INPUT_COLUMNS) + names + list(RESULT_COLUMNS) + measured


# --- one point ----------------------------------------------------------------------------------
