"""
The rigid, non-parallel jaw of Section 3.1 and its adaptivity area (pure numpy).

Geometry (Figs 2-4 of the paper, lost; implied by eq. 15): the basing stop S is the origin on the
base (guide) plane; a cylinder of radius R lies on the base with its centre at height R and at the
distance ``a + R`` from S (``a`` is the gap between the part and the stop); the hinge N of the
active link 7 is at height H and a horizontal distance b1 behind S; the active face of link 7 makes
the angle ``alpha`` with the base. Walls 8 and 9, ``2 b`` apart, bound the part's length l.

Everything is in SI units (m, rad) unless a name ends in ``_deg``. The paper's numerical example
(mm) is ``config/rigid_jaw_example.yaml`` in m. docs/theory/README.md lists the misprints
corrected here.
"""

from dataclasses import asdict, dataclass, fields
import math
from pathlib import Path
from typing import Optional, Union

from adaptive_gripper.documents import read_document
from adaptive_gripper.files import config_path
import numpy as np
from numpy.typing import ArrayLike, NDArray

#: Name of the packaged design file with the paper's numerical example.
EXAMPLE_FILE = 'rigid_jaw_example.yaml'

#: Largest length or height of a design parameter in m: the theory holds for any size, but a
#: gripper beyond this is a typing error (and 1e300 m overflows the analysis).
MAX_LENGTH = 10.0

# Inclusive boundaries with a rounding margin, so that the corners of the polygon test inside.
_LENGTH_TOL = 1e-12

_LENGTHS = ('H', 'b1', 'b', 'e', 'a_max', 'l_min', 'l_max', 'R_nom')
_HEIGHTS = ('c', 'h')
_FRICTIONS = ('f1', 'f2', 'f3')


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

    def __post_init__(self) -> None:
        """Validate every field; raise ValueError naming the first bad one."""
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
        if not (2.0 * self.b - self.e - _LENGTH_TOL <= self.l_min
                and self.l_max <= 2.0 * self.b + _LENGTH_TOL):
            raise ValueError(f'parameters l_min, l_max ({self.l_min}, {self.l_max}) must lie in '
                             f'[2 b - e, 2 b] = [{2 * self.b - self.e}, {2 * self.b}] (eq. 9)')
        if alpha_bounds(self)[0] >= alpha_bounds(self)[1]:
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

    :param data: mapping with exactly the keys of :class:`RigidJawParams`, numbers in SI units
    :param source: where the mapping came from, for error messages (e.g. a file name)
    :return: the validated parameters
    :raises ValueError: naming a missing, unknown or non-numeric key, or an invalid value
    """
    if not isinstance(data, dict):
        raise ValueError(f'{source}: expected a mapping of parameters, got {type(data).__name__}')
    names = [item.name for item in fields(RigidJawParams)]
    missing = [name for name in names if name not in data]
    if missing:
        raise ValueError(f'{source}: missing parameter(s) {", ".join(missing)}')
    unknown = sorted(str(key) for key in data if key not in names)
    if unknown:
        raise ValueError(f'{source}: unknown parameter(s) {", ".join(unknown)} '
                         f'(expected {", ".join(names)})')
    try:
        return RigidJawParams(**{name: data[name] for name in names})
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


# Section 2.1: adaptive factors ---------------------------------------------------------------

def k_ex(f_ex: float, f_fin: float, d_nom: float) -> float:
    """
    Return the external adaptive factor ``[F(alpha_ex) - F(alpha_fin)] / d_nom`` (eq. 3).

    :param f_ex: the pose coordinate F at the extreme initial posture (m, or rad)
    :param f_fin: the same coordinate at the final posture
    :param d_nom: nominal distinctive dimension of the part, m, > 0
    :return: the dimensionless factor
    :raises ValueError: for a non-finite input or ``d_nom <= 0``
    """
    _check_positive(d_nom, 'd_nom')
    _check_finite(f_ex, 'f_ex')
    _check_finite(f_fin, 'f_fin')
    return (f_ex - f_fin) / d_nom


def k_in(d_max: float, d_min: float, d_nom: float) -> float:
    """
    Return the internal adaptive factor ``(d_max - d_min) / d_nom`` (eq. 4).

    :param d_max: largest distinctive dimension the gripper clamps, m
    :param d_min: smallest one, m
    :param d_nom: nominal one, m, > 0
    :return: the dimensionless factor
    :raises ValueError: for a non-finite input, ``d_nom <= 0`` or ``d_min > d_max``
    """
    _check_positive(d_nom, 'd_nom')
    _check_finite(d_max, 'd_max')
    _check_finite(d_min, 'd_min')
    if d_min > d_max:
        raise ValueError(f'd_min ({d_min}) must not exceed d_max ({d_max})')
    return (d_max - d_min) / d_nom


def _check_finite(value: float, name: str) -> None:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.floating)) \
            or not math.isfinite(value):
        raise ValueError(f'{name} must be a finite number, got {value!r}')


def _check_positive(value: float, name: str) -> None:
    _check_finite(value, name)
    if value <= 0.0:
        raise ValueError(f'{name} must be positive, got {value!r}')


def _check_friction(value: float, name: str) -> None:
    _check_finite(value, name)
    if not 0.0 <= value <= 1.0:
        raise ValueError(f'friction factor {name} must lie in [0, 1], got {value!r}')


# (I) long position of the part: eqs. 9, 10 and the angle psi ----------------------------------

def long_position_ok(l: ArrayLike, params: RigidJawParams) -> NDArray[np.bool_]:  # noqa: E741
    """
    Test condition (9), ``2 b - e <= l <= 2 b`` (boundaries included), elementwise.

    :param l: part length(s) in m, any shape
    :param params: the design
    :return: bool array of the shape of ``l``
    """
    length = np.asarray(l, dtype=np.float64)
    return ((length >= 2.0 * params.b - params.e - _LENGTH_TOL)
            & (length <= 2.0 * params.b + _LENGTH_TOL))


def k_int_l(params: RigidJawParams) -> float:
    """
    Return the internal adaptive factor on the length, ``(l_max - l_min) / l_max`` (eq. 9).

    Equal to ``e / l`` when the length range is the whole of (9).
    """
    return (params.l_max - params.l_min) / params.l_max


def no_self_braking(d: ArrayLike, l: ArrayLike,  # noqa: E741
                    b: float, f: float) -> NDArray[np.bool_]:
    """
    Test condition (10), ``d^2 + l^2 > 4 b^2 (1 + f^2)``: the part cannot wedge between walls.

    :param d: cross dimension(s) of the part (2 R for a cylinder), m
    :param l: length(s), m (broadcast with ``d``)
    :param b: half the wall distance, m
    :param f: friction factor part/wall
    :return: bool array of the broadcast shape
    """
    d = np.asarray(d, dtype=np.float64)
    length = np.asarray(l, dtype=np.float64)
    return d * d + length * length > 4.0 * b * b * (1.0 + f * f)


def d_min_for_length(l: ArrayLike, params: RigidJawParams) -> NDArray[np.float64]:  # noqa: E741
    """
    Return the smallest cross dimension allowed by (10) at length l (0 when (10) always holds).

    Example: the paper's design at l = 40 mm gives 8.0 mm (R_min = 4.0 mm); at 35 mm, 20.95 mm.

    :param l: part length(s) in m
    :param params: the design (uses b and the wall friction f3)
    :return: ``sqrt(max(4 b^2 (1 + f3^2) - l^2, 0))`` in m, shape of ``l``
    """
    length = np.asarray(l, dtype=np.float64)
    return np.sqrt(np.maximum(4.0 * params.b ** 2 * (1.0 + params.f3 ** 2) - length ** 2, 0.0))


def psi_max(d: float, l: float, f: float) -> float:  # noqa: E741
    """
    Return the largest tolerated misalignment ``arctan(d / l) - arctan(f)`` of the axis, rad.

    :param d: cross dimension, m, > 0
    :param l: length, m, > 0
    :param f: friction factor part/wall, in [0, 1]
    :return: psi_max in rad; 0 when no misalignment is tolerated (``d / l <= f``)
    """
    _check_positive(d, 'd')
    _check_positive(l, 'l')
    _check_friction(f, 'f')
    return max(math.atan(d / l) - math.atan(f), 0.0)


def k_ext_psi(d: float, l: float, f: float) -> float:  # noqa: E741
    """
    Return the external adaptive factor on the angle psi, ``2 l tan(psi_max) / d``.

    In closed form ``2 (d - f l) / (d + f d^2 / l)`` (the printed simplification is wrong, see
    docs/theory/README.md). Example: d = 20, l = 38 (mm), f = 0.2 give 1.122.

    :param d: cross dimension, m, > 0
    :param l: length, m, > 0
    :param f: friction factor part/wall, in [0, 1]
    :return: the dimensionless factor, 0 when no misalignment is tolerated
    """
    _check_positive(d, 'd')
    _check_positive(l, 'l')
    _check_friction(f, 'f')
    return max(2.0 * (d - f * l) / (d + f * d * d / l), 0.0)


# (II) clamping a cylinder: eqs. 14-17 ---------------------------------------------------------

def alpha_bounds(params: RigidJawParams) -> tuple[float, float]:
    """
    Return the bounds of eq. (14), ``(arctan(k_f f2), arctan(1 / (k_f f1)))`` in rad.

    The lower bound lets the part slide toward S (eqs. 11, 12 with P3 = 0); the upper one keeps
    it from slipping up the stop. Example: k_f = 1.3, f1 = f2 = 0.2 give 14.574 and 75.426 deg.
    """
    lower = math.atan(params.k_f * params.f2)
    upper = math.pi / 2.0 if params.f1 == 0.0 else math.atan(1.0 / (params.k_f * params.f1))
    return lower, upper


def _solve_angle(cos_coef: ArrayLike, sin_coef: ArrayLike, rhs: ArrayLike) -> NDArray[np.float64]:
    """
    Solve ``A cos(alpha) - B sin(alpha) = C`` for alpha in (0, pi/2); NaN where none exists.

    With ``rho = hypot(A, B)``, ``phi = atan2(B, A)`` it reads ``rho cos(alpha + phi) = C``, so
    ``alpha = arccos(C / rho) - phi``, the root that grows as C falls (the closing link).
    """
    cos_coef = np.asarray(cos_coef, dtype=np.float64)
    sin_coef = np.asarray(sin_coef, dtype=np.float64)
    rho = np.hypot(cos_coef, sin_coef)
    with np.errstate(invalid='ignore', divide='ignore'):
        ratio = np.asarray(rhs, dtype=np.float64) / rho
        alpha = np.arccos(np.where(np.abs(ratio) <= 1.0, ratio, np.nan)) \
            - np.arctan2(sin_coef, cos_coef)
    return np.where((alpha > 0.0) & (alpha < math.pi / 2.0), alpha, np.nan)


def alpha_cur(a: ArrayLike, R: ArrayLike, params: RigidJawParams) -> NDArray[np.float64]:
    """
    Return the angle of the active link 7 on a cylinder, eq. (15) solved in closed form.

    ``(H - R) cos(alpha) - (b1 + a + R) sin(alpha) = R + h - c``. Example (paper's design):
    a = 0, R = 10 mm give 41.35 deg.

    :param a: gap(s) between the part and the stop S, m
    :param R: cylinder radius (radii), m (broadcast with ``a``)
    :param params: the design
    :return: alpha in rad, broadcast shape; NaN where no angle in (0, pi/2) fits
    """
    a = np.asarray(a, dtype=np.float64)
    radius = np.asarray(R, dtype=np.float64)
    return _solve_angle(params.H - radius, params.b1 + a + radius, radius + params.h - params.c)


def a_line(alpha: float, params: RigidJawParams) -> tuple[float, float]:
    """
    Return eq. (16) at a constant angle as ``(intercept, slope)``: ``a = intercept + slope R``.

    ``a = H cot(alpha) - b1 + (c - h) / sin(alpha) - (1 + cot(alpha) + 1 / sin(alpha)) R``.
    Example: at alpha_min of the paper's design, a = 168.23 mm - 8.8202 R.

    :param alpha: the angle of link 7 in rad, in (0, pi/2)
    :param params: the design
    :return: intercept in m, slope (dimensionless, negative)
    """
    _check_finite(alpha, 'alpha')
    if not 0.0 < alpha < math.pi / 2.0:
        raise ValueError(f'alpha must lie in (0, pi/2) rad, got {alpha!r}')
    cot, inv_sin = 1.0 / math.tan(alpha), 1.0 / math.sin(alpha)
    intercept = params.H * cot - params.b1 + (params.c - params.h) * inv_sin
    return intercept, -(1.0 + cot + inv_sin)


def normal_force(m_act: ArrayLike, pressure_angle: ArrayLike, a: ArrayLike, R: ArrayLike,
                 alpha: ArrayLike, params: RigidJawParams) -> NDArray[np.float64]:
    """
    Return the normal force of link 7 on a cylinder from the active moment, eq. (13).

    ``P_n = M_act cos(lambda) / [(H - R) sin(alpha) + (b1 + a + R) cos(alpha)]``.

    :param m_act: active moment about the hinge N, N m
    :param pressure_angle: pressure angle lambda at the contact point Q, rad
    :param a: gap(s) between the part and the stop S, m
    :param R: cylinder radius (radii), m
    :param alpha: angle(s) of link 7, rad; all arguments broadcast together
    :param params: the design
    :return: P_n in N (inf where the lever arm vanishes)
    """
    alpha = np.asarray(alpha, dtype=np.float64)
    radius = np.asarray(R, dtype=np.float64)
    lever = ((params.H - radius) * np.sin(alpha)
             + (params.b1 + np.asarray(a, dtype=np.float64) + radius) * np.cos(alpha))
    with np.errstate(divide='ignore'):
        return np.asarray(m_act, dtype=np.float64) * np.cos(pressure_angle) / lever


def force_components(p_n: ArrayLike, alpha: ArrayLike) -> tuple:
    """
    Split the normal force of link 7 into its horizontal and vertical parts, eq. (12).

    :param p_n: normal force(s) P_n, N
    :param alpha: angle(s) of link 7, rad
    :return: ``(P1, P2) = (P_n sin(alpha), P_n cos(alpha))`` in N: P1 pushes the part toward S,
        P2 presses it on the base
    """
    p_n = np.asarray(p_n, dtype=np.float64)
    alpha = np.asarray(alpha, dtype=np.float64)
    return p_n * np.sin(alpha), p_n * np.cos(alpha)


def moves_toward_stop(alpha: ArrayLike, params: RigidJawParams) -> NDArray[np.bool_]:
    """
    Test eq. (11) with P3 = 0: ``P1 - k_f f2 P2 > 0``, i.e. ``tan(alpha) > k_f f2``.

    The part slides toward the stop S when (9) and (10) keep the walls free of friction (the
    printed ``P2 f2 - P3 f3`` should be a sum, see docs/theory/README.md; with P3 = 0 both agree).

    :param alpha: angle(s) of link 7, rad
    :param params: the design (uses k_f and f2)
    :return: bool array of the shape of ``alpha``
    """
    return np.tan(np.asarray(alpha, dtype=np.float64)) > params.k_f * params.f2


def radius_at_stop(alpha_fin: float, params: RigidJawParams) -> float:
    """
    Return the radius clamped at the stop (a = 0) with the final angle alpha_fin, eq. (17).

    ``R = (H cos(alpha) - b1 sin(alpha) + c - h) / (1 + cos(alpha) + sin(alpha))``. Example: at
    alpha_min of the paper's design, 19.07 mm (the paper's R_max 19.1 mm).

    :param alpha_fin: final angle in rad, in (0, pi/2)
    :param params: the design
    :return: R in m (may be negative: no cylinder fits at that angle)
    """
    intercept, slope = a_line(alpha_fin, params)
    return -intercept / slope


def radius_min(l: ArrayLike, params: RigidJawParams) -> NDArray[np.float64]:  # noqa: E741
    """
    Return the smallest clampable radius at length l, m (the left edge of the area).

    The larger of: R from (10) with d = 2 R, and R from (17) at alpha_max (beyond it the final
    angle would exceed the upper bound of (14)), and 0.

    :param l: part length(s), m
    :param params: the design
    :return: R_min in m, shape of ``l``
    """
    alpha_max = alpha_bounds(params)[1]
    floor = max(radius_at_stop(alpha_max, params), 0.0) if alpha_max < math.pi / 2.0 else 0.0
    return np.maximum(0.5 * d_min_for_length(l, params), floor)


def inside(R: ArrayLike, a: ArrayLike, l: ArrayLike,  # noqa: E741
           params: RigidJawParams) -> NDArray[np.bool_]:
    """
    Test whether the jaw clamps a cylinder (R, l) starting at the gap a (the adaptivity area).

    A point is inside when (9) holds for l, (10) for d = 2 R, ``0 <= a <= a_max``, and the angle
    of link 7 stays within (14) from the start to the stop. Because alpha from (15) falls as a
    or R grows (while the lever arm of eq. 13 is positive), that is ``a`` on or below the line
    (16) at alpha_min and R at or right of (17) at alpha_max: linear tests, no trigonometry per
    point. Boundaries are included, to a 1e-12 m rounding margin, so the polygon's corners test
    inside.

    :param R: cylinder radius (radii), m
    :param a: initial gap(s) between the part and the stop S, m
    :param l: part length(s), m; R, a, l broadcast together
    :param params: the design
    :return: bool array of the broadcast shape
    """
    radius = np.asarray(R, dtype=np.float64)
    gap = np.asarray(a, dtype=np.float64)
    intercept, slope = a_line(alpha_bounds(params)[0], params)
    length = np.asarray(l, dtype=np.float64)
    if length.ndim == 0:
        if not long_position_ok(length, params):
            return np.zeros(np.broadcast(radius, gap).shape, dtype=bool)
        left = float(radius_min(length, params))
        ok = radius > 0.0
    else:
        left = radius_min(length, params)
        ok = long_position_ok(length, params) & (radius > 0.0)
    ok = ok & (radius >= left - _LENGTH_TOL)
    ok &= gap >= -_LENGTH_TOL
    ok &= gap <= params.a_max + _LENGTH_TOL
    ok &= gap <= intercept + slope * radius + _LENGTH_TOL
    return ok


def adaptivity_polygon(l: float, params: RigidJawParams) -> NDArray[np.float64]:  # noqa: E741
    """
    Return the adaptivity area at length l as a convex polygon in the (R, a) plane (Fig. 6).

    The box ``R >= R_min(l)``, ``0 <= a <= a_max`` cut by ``a <= intercept + slope R`` (16 at
    alpha_min). For the paper's design: l = 35 mm gives the triangle (10.48, 0), (19.07, 0),
    (10.48, 75.8) mm; l = 40 mm the quadrangle (4.0, 0), (19.07, 0), (10.0, 80), (4.0, 80) mm.

    :param l: part length in m
    :param params: the design
    :return: vertices ``[[R, a], ...]`` in m, counter-clockwise from (R_min, 0), shape (K, 2);
        K = 0 when the design clamps no cylinder of this length
    :raises ValueError: for a non-finite or non-positive length
    """
    _check_positive(l, 'l')
    if not long_position_ok(l, params):
        return np.zeros((0, 2))
    intercept, slope = a_line(alpha_bounds(params)[0], params)
    left = float(radius_min(l, params))
    right = -intercept / slope  # where the line (16) meets a = 0: R_max, eq. (17)
    if right <= left:
        return np.zeros((0, 2))
    top_left = intercept + slope * left
    if top_left <= params.a_max:
        corners = [(left, 0.0), (right, 0.0), (left, top_left)]
    else:
        corners = [(left, 0.0), (right, 0.0), ((params.a_max - intercept) / slope, params.a_max),
                   (left, params.a_max)]
    return np.array(corners, dtype=np.float64)


@dataclass(frozen=True)
class RigidJawAnalysis:
    """
    The Section 3.1 numbers of a design (SI: m, rad; ``*_deg`` in degrees).

    :param alpha_min_deg: lower bound of (14), deg
    :param alpha_max_deg: upper bound of (14), deg
    :param a_line_intercept: eq. (16) at alpha_min, ``a = intercept + slope R``: intercept, m
    :param a_line_slope: its slope (dimensionless)
    :param R_min: smallest clampable radius at a = 0, l = l_max, m
    :param R_max: largest clampable radius at a = 0 (eq. 17 at alpha_min), m
    :param K_int_R: ``(R_max - R_min) / R_nom``
    :param K_ex_a: ``(a_max - 0) / R_nom``
    :param K_int_l: ``(l_max - l_min) / l_max`` (eq. 9)
    :param psi_max_deg: largest axis misalignment at d = 2 R_nom, l = l_max, deg
    :param K_ext_psi: ``2 l tan(psi_max) / d`` at d = 2 R_nom, l = l_max
    :param adaptivity_area: ``[(l, polygon (K, 2) in m)]`` for l_min and l_max
    """

    alpha_min_deg: float
    alpha_max_deg: float
    a_line_intercept: float
    a_line_slope: float
    R_min: float
    R_max: float
    K_int_R: float
    K_ex_a: float
    K_int_l: float
    psi_max_deg: float
    K_ext_psi: float
    adaptivity_area: list

    def as_dict(self) -> dict:
        """Return the analysis with the contract's JSON keys (lists, not arrays)."""
        data = asdict(self)
        data['adaptivity_area'] = [{'l': length, 'polygon': polygon.tolist()}
                                   for length, polygon in self.adaptivity_area]
        return data


def analyze(params: RigidJawParams) -> RigidJawAnalysis:
    """
    Compute the Section 3.1 analysis of a design (what ``adaptive-gripper analyze`` prints).

    :param params: the design
    :return: the :class:`RigidJawAnalysis`
    """
    alpha_min, alpha_max = alpha_bounds(params)
    intercept, slope = a_line(alpha_min, params)
    r_min = float(radius_min(params.l_max, params))
    r_max = radius_at_stop(alpha_min, params)
    d_nom = 2.0 * params.R_nom
    return RigidJawAnalysis(
        alpha_min_deg=math.degrees(alpha_min), alpha_max_deg=math.degrees(alpha_max),
        a_line_intercept=intercept, a_line_slope=slope, R_min=r_min, R_max=r_max,
        K_int_R=k_in(r_max, min(r_min, r_max), params.R_nom),
        K_ex_a=k_ex(params.a_max, 0.0, params.R_nom), K_int_l=k_int_l(params),
        psi_max_deg=math.degrees(psi_max(d_nom, params.l_max, params.f3)),
        K_ext_psi=k_ext_psi(d_nom, params.l_max, params.f3),
        adaptivity_area=[(length, adaptivity_polygon(length, params))
                         for length in (params.l_min, params.l_max)])


# (III) clamping an equilateral prism ----------------------------------------------------------

def alpha_cur_prism(a: ArrayLike, d: ArrayLike, params: RigidJawParams) -> NDArray[np.float64]:
    """
    Return the angle of link 7 on an equilateral prism of side d (Section 3.1 III).

    ``(H - d sqrt(3) / 2) cos(alpha) - (b1 + a + d / 2) sin(alpha) = h - c``, in closed form.

    :param a: gap(s) between the part and the stop S, m
    :param d: side(s) of the equilateral section, m (broadcast with ``a``)
    :param params: the design
    :return: alpha in rad; NaN where no angle in (0, pi/2) fits
    """
    a = np.asarray(a, dtype=np.float64)
    side = np.asarray(d, dtype=np.float64)
    return _solve_angle(params.H - side * math.sqrt(3.0) / 2.0, params.b1 + a + side / 2.0,
                        np.full(np.broadcast(a, side).shape, params.h - params.c))


def prism_no_upset(alpha: ArrayLike, params: RigidJawParams) -> NDArray[np.bool_]:
    """
    Test the prism's no-upset condition ``tan(alpha) < k_b sqrt(3)`` elementwise.

    :param alpha: angle(s) of link 7, rad (alpha_fin or alpha_cur)
    :param params: the design (uses k_b)
    :return: bool array of the shape of ``alpha``
    """
    return np.tan(np.asarray(alpha, dtype=np.float64)) < params.k_b * math.sqrt(3.0)
