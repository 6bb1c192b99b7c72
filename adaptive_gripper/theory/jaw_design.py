"""
The design parameters of the rigid, non-parallel jaw (Section 3.1) and their YAML files.

A design is a :class:`RigidJawParams`, validated when it is built; :func:`load_params` reads one
from a YAML file (SI units, m), by default the packaged ``config/rigid_jaw_example.yaml``, the
paper's numerical example. The formulas that use a design are in
:mod:`adaptive_gripper.theory.jaw_equations` and :mod:`adaptive_gripper.theory.jaw_area`.
"""

from dataclasses import asdict, dataclass, fields
import math
from pathlib import Path
from typing import Optional, Union

from adaptive_gripper.documents import read_document
from adaptive_gripper.files import config_path
from adaptive_gripper.theory.jaw_equations import LENGTH_TOL
import numpy as np

#: Name of the packaged design file with the paper's numerical example.
EXAMPLE_FILE = 'rigid_jaw_example.yaml'
#: Metres to millimetres: the designs are in SI units, the reports and figures in mm.
TO_MM = 1000.0

#: Largest length or height of a design parameter in m: the theory holds for any size, but a
#: gripper beyond this is a typing error (and 1e300 m overflows the analysis).
MAX_LENGTH = 10.0

#: Keys a design file may leave out; each defaults to the value of the key named here.
OPTIONAL_KEYS = {'f7': 'f1'}

_LENGTHS = ('H', 'b1', 'b', 'e', 'a_max', 'l_min', 'l_max', 'R_nom')
_HEIGHTS = ('c', 'h')
_FRICTIONS = ('f1', 'f2', 'f3', 'f7')


@dataclass(frozen=True)
class RigidJawParams:
    """
    Design parameters of the rigid non-parallel jaw (Figs 2-4), SI units.

    :param H: height of the hinge N of the active link 7 above the base, m
    :param b1: horizontal distance of N behind the stop S, m
    :param c: height parameter of the active face of link 7 (eq. 15), m
    :param h: height of the basing stop S (eq. 15), m
    :param b: half the distance between the walls 8 and 9, m
    :param e: width of the active link 7, m
    :param f1: friction factor along the contact surface of the stop S, in [0, 1]
    :param f2: friction factor between the part and the base, in [0, 1]
    :param f3: friction factor between the part and the walls (the f of eq. 10), in [0, 1]
    :param k_f: safety factor on friction (eqs. 11, 14), >= 1
    :param k_b: safety factor against upsetting a prism (Section 3.1 III), > 0
    :param a_max: largest initial gap between the part and the stop, m
    :param l_min: shortest part length, m
    :param l_max: longest part length, m
    :param R_nom: nominal part radius for the adaptive factors, m
    :param f7: friction factor between the part and the active face of link 7, in [0, 1]; used
        by the ``'coulomb'`` model only (the paper has no such factor); None (the default) takes
        f1, as both are faces of the jaw's links
    """

    H: float
    b1: float
    c: float
    h: float
    b: float
    e: float
    f1: float
    f2: float
    f3: float
    k_f: float
    k_b: float
    a_max: float
    l_min: float
    l_max: float
    R_nom: float
    f7: Optional[float] = None

    def __post_init__(self) -> None:
        """Validate every field; raise ValueError naming the first bad one."""
        if self.f7 is None:
            object.__setattr__(self, 'f7', self.f1)
        for item in fields(self):
            value = getattr(self, item.name)
            if isinstance(value, bool) or not isinstance(value, (int, float, np.floating)):
                raise ValueError(f'parameter {item.name} must be a number, got {value!r}')
            if not math.isfinite(value):
                raise ValueError(f'parameter {item.name} must be finite, got {value!r}')
            object.__setattr__(self, item.name, float(value))
        for name in _LENGTHS:
            if getattr(self, name) <= 0.0:
                raise ValueError(f'parameter {name} must be a positive length in m, '
                                 f'got {getattr(self, name)!r}')
        for name in _LENGTHS + _HEIGHTS:
            if getattr(self, name) > MAX_LENGTH:
                raise ValueError(f'parameter {name} = {getattr(self, name)!r} m is larger than '
                                 f'{MAX_LENGTH:g} m')
        for name in _HEIGHTS:
            if getattr(self, name) < 0.0:
                raise ValueError(f'parameter {name} must be a height >= 0 in m, '
                                 f'got {getattr(self, name)!r}')
        for name in _FRICTIONS:
            if not 0.0 <= getattr(self, name) <= 1.0:
                raise ValueError(f'friction factor {name} must lie in [0, 1], '
                                 f'got {getattr(self, name)!r}')
        if self.k_f < 1.0:
            raise ValueError(f'safety factor k_f must be >= 1, got {self.k_f!r}')
        if self.k_b <= 0.0:
            raise ValueError(f'safety factor k_b must be positive, got {self.k_b!r}')
        if self.l_min > self.l_max:
            raise ValueError(f'parameter l_min ({self.l_min}) must not exceed '
                             f'l_max ({self.l_max})')
        if self.e >= 2.0 * self.b:
            raise ValueError(f'parameter e ({self.e}) must be smaller than the wall distance '
                             f'2 b ({2.0 * self.b})')
        if not (2.0 * self.b - self.e - LENGTH_TOL <= self.l_min
                and self.l_max <= 2.0 * self.b + LENGTH_TOL):
            raise ValueError(f'parameters l_min, l_max ({self.l_min}, {self.l_max}) must lie in '
                             f'[2 b - e, 2 b] = [{2 * self.b - self.e}, {2 * self.b}] (eq. 9)')
        # arctan(k_f f2) < arctan(1 / (k_f f1)), the two sides of eq. (14).
        if self.k_f ** 2 * self.f1 * self.f2 >= 1.0:
            raise ValueError(f'friction factors f1, f2 with k_f = {self.k_f} leave no angle '
                             'between the bounds of eq. 14 (k_f^2 f1 f2 must be < 1)')

    def as_dict(self) -> dict:
        """Return the parameters as a plain dict (keys as in the YAML file)."""
        return asdict(self)


def default_params_path() -> Path:
    """Return the path of the packaged default design (the paper's numerical example)."""
    try:
        return config_path(EXAMPLE_FILE)
    except FileNotFoundError as error:
        raise ValueError(f'cannot find the packaged design file: {error}') from None


def params_from_mapping(data: object, source: str = 'parameters') -> RigidJawParams:
    """
    Build :class:`RigidJawParams` from a mapping, checking every key.

    :param data: mapping with the keys of :class:`RigidJawParams`, numbers in SI units; the
        keys of :data:`OPTIONAL_KEYS` may be left out
    :param source: where the mapping came from, for error messages (e.g. a file name)
    :return: the validated parameters
    :raises ValueError: naming a missing, unknown or non-numeric key, or an invalid value
    """
    if not isinstance(data, dict):
        raise ValueError(f'{source}: expected a mapping of parameters, got {type(data).__name__}')
    names = [item.name for item in fields(RigidJawParams)]
    missing = [name for name in names if name not in data and name not in OPTIONAL_KEYS]
    if missing:
        raise ValueError(f'{source}: missing parameter(s) {", ".join(missing)}')
    unknown = sorted(str(key) for key in data if key not in names)
    if unknown:
        raise ValueError(f'{source}: unknown parameter(s) {", ".join(unknown)} '
                         f'(expected {", ".join(names)})')
    for name in OPTIONAL_KEYS:
        if name in data and data[name] is None:
            raise ValueError(f'{source}: parameter {name} must be a number, got None (leave it '
                             f'out to take {OPTIONAL_KEYS[name]})')
    try:
        return RigidJawParams(**{name: data[name] for name in names if name in data})
    except ValueError as exc:
        raise ValueError(f'{source}: {exc}') from None


def load_params(path: Optional[Union[str, Path]] = None) -> RigidJawParams:
    """
    Load a rigid-jaw design from a YAML file.

    :param path: YAML file with the keys of :class:`RigidJawParams` (SI); None for the packaged
        ``config/rigid_jaw_example.yaml``, the paper's numerical example
    :return: the validated parameters
    :raises ValueError: for an unreadable file, invalid YAML, or a missing, unknown, non-numeric
        or out-of-range parameter (the message names it)
    """
    file = default_params_path() if path is None else Path(path)
    return params_from_mapping(read_document(file), str(file))
