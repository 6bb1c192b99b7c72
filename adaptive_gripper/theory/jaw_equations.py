"""
The formulas of the rigid, non-parallel jaw of Section 3.1 (pure numpy, no file access).

Geometry (Figs 2-4 of the paper, lost; implied by eq. 15): the basing stop S is the origin on the
base (guide) plane; a cylinder of radius R lies on the base with its centre at height R and at the
distance ``a + R`` from S (``a`` is the gap between the part and the stop); the hinge N of the
active link 7 is at height H and a horizontal distance b1 behind S; the active face of link 7 makes
the angle ``alpha`` with the base. Walls 8 and 9, ``2 b`` apart, bound the part's length l.

Two models of the friction that holds a part back while link 7 pushes it toward S (``MODELS``):

- ``'paper'``: eqs. (11)-(14) as printed (with the sign corrected), the push of link 7 against the
  base friction alone: the part moves while ``tan(alpha) > k_f f2``.
- ``'coulomb'``: Coulomb friction on both faces, the base (f2) and link 7's face (f7). A cylinder
  touching only the two is a two-force body and self-locks while ``tan(alpha / 2) <= min(f2,
  f7)``; a part that cannot roll (a prism on its face) self-locks while
  ``alpha <= arctan f2 + arctan f7``, the classic wedge condition. No safety factor: the bound is
  where a real part stops moving.

Everything is in SI units (m, rad) unless a name ends in ``_deg``; docs/theory/README.md derives
the formulas and lists the misprints of the paper corrected here.
"""

import math
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

if TYPE_CHECKING:
    from adaptive_gripper.theory.jaw_design import RigidJawParams

#: The friction models of the lower bound on alpha: the paper's eq. (14), and both faces.
MODELS = ('paper', 'coulomb')

#: Inclusive boundaries with a rounding margin (m), so that the corners of the polygon test
#: inside.
LENGTH_TOL = 1e-12


def check_finite(value: float, name: str) -> None:
    """Raise ValueError naming ``name`` unless ``value`` is a finite real number."""
    if isinstance(value, bool) or not isinstance(value, (int, float, np.floating)) \
            or not math.isfinite(value):
        raise ValueError(f'{name} must be a finite number, got {value!r}')


def check_positive(value: float, name: str) -> None:
    """Raise ValueError naming ``name`` unless ``value`` is finite and > 0."""
    check_finite(value, name)
    if value <= 0.0:
        raise ValueError(f'{name} must be positive, got {value!r}')


def check_friction(value: float, name: str) -> None:
    """Raise ValueError naming ``name`` unless ``value`` is a friction factor in [0, 1]."""
    check_finite(value, name)
    if not 0.0 <= value <= 1.0:
        raise ValueError(f'friction factor {name} must lie in [0, 1], got {value!r}')


def check_model(model: str) -> None:
    """Raise ValueError unless ``model`` is one of :data:`MODELS`."""
    if model not in MODELS:
        raise ValueError(f'unknown friction model {model!r} (expected one of '
                         f'{", ".join(MODELS)})')


# (I) long position of the part: eqs. 9, 10 and the angle psi ----------------------------------

def long_position_ok(l: ArrayLike, params: 'RigidJawParams') -> NDArray[np.bool_]:  # noqa: E741
    """
    Test condition (9), ``2 b - e <= l <= 2 b`` (boundaries included), elementwise.

    :param l: part length(s) in m, any shape
    :param params: the design
    :return: bool array of the shape of ``l``
    """
    length = np.asarray(l, dtype=np.float64)
    return ((length >= 2.0 * params.b - params.e - LENGTH_TOL)
            & (length <= 2.0 * params.b + LENGTH_TOL))


def k_int_l(params: 'RigidJawParams') -> float:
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


def d_min_for_length(l: ArrayLike, params: 'RigidJawParams') -> NDArray[np.float64]:  # noqa: E741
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
    check_positive(d, 'd')
    check_positive(l, 'l')
    check_friction(f, 'f')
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
    check_positive(d, 'd')
    check_positive(l, 'l')
    check_friction(f, 'f')
    return max(2.0 * (d - f * l) / (d + f * d * d / l), 0.0)


# (II) the friction bounds on alpha: eqs. 11, 12, 14 and both faces ----------------------------

def cylinder_locking_angle(f_base: float, f_face: float) -> float:
    """
    Return the angle below which a cylinder self-locks between the base and link 7, rad.

    Touching only the base and the face, the cylinder is a two-force body: both contact forces lie
    on the chord between the contact points, at ``alpha / 2`` to both normals, so it locks while
    ``tan(alpha / 2) <= min(f_base, f_face)``. Example: 0.2 and 0.2 give 22.62 deg.

    :param f_base: friction factor part/base (f2), in [0, 1]
    :param f_face: friction factor part/link 7's face (f7), in [0, 1]
    :return: ``2 arctan(min(f_base, f_face))`` in rad
    """
    check_friction(f_base, 'f_base')
    check_friction(f_face, 'f_face')
    return 2.0 * math.atan(min(f_base, f_face))


def wedge_locking_angle(f_base: float, f_face: float) -> float:
    """
    Return the angle below which a part that cannot roll self-locks (the wedge condition), rad.

    A part that slides without turning, such as the prism of (III) on its face (the face takes
    the moment), needs its two contact forces inside their friction cones only:
    ``alpha > arctan f_base + arctan f_face`` to move. Example: 0.2 and 0.2 give 22.62 deg, 0.1 and
    0.3 give 22.41 deg (a cylinder there: 11.42 deg).

    :param f_base: friction factor part/base (f2), in [0, 1]
    :param f_face: friction factor part/link 7's face (f7), in [0, 1]
    :return: ``arctan f_base + arctan f_face`` in rad
    """
    check_friction(f_base, 'f_base')
    check_friction(f_face, 'f_face')
    return math.atan(f_base) + math.atan(f_face)


def lower_bound(params: 'RigidJawParams', model: str = 'paper', part: str = 'cylinder') -> float:
    """
    Return the smallest angle of link 7 at which the part still moves toward S, rad.

    ``'paper'``: ``arctan(k_f f2)`` (eq. 14, for the cylinder and the prism alike); ``'coulomb'``:
    :func:`cylinder_locking_angle` or, for ``part='prism'``, :func:`wedge_locking_angle` of f2
    and f7. Example (the paper's design): 14.57 deg and 22.62 deg.

    :param params: the design
    :param model: one of :data:`MODELS`
    :param part: ``'cylinder'`` or ``'prism'``
    :raises ValueError: for an unknown model or part
    """
    check_model(model)
    if part not in ('cylinder', 'prism'):
        raise ValueError(f"unknown part {part!r} (expected 'cylinder' or 'prism')")
    if model == 'paper':
        return math.atan(params.k_f * params.f2)
    if part == 'prism':
        return wedge_locking_angle(params.f2, params.f7)
    return cylinder_locking_angle(params.f2, params.f7)


def alpha_bounds(params: 'RigidJawParams', model: str = 'paper') -> tuple[float, float]:
    """
    Return the bounds on the angle of link 7 on a cylinder, ``(lower, upper)`` in rad.

    The lower bound lets the part move toward S (:func:`lower_bound`); the upper one,
    ``arctan(1 / (k_f f1))`` of eq. (14) in both models, keeps it from slipping up the stop.
    Example: k_f = 1.3, f1 = f2 = 0.2 give 14.574 and 75.426 deg; ``'coulomb'`` with f7 = 0.2
    gives 22.620 and 75.426 deg. The lower bound may reach the upper one in ``'coulomb'``: then
    no cylinder clamps.

    :param params: the design
    :param model: one of :data:`MODELS`
    """
    upper = math.pi / 2.0 if params.f1 == 0.0 else math.atan(1.0 / (params.k_f * params.f1))
    return lower_bound(params, model), upper


def moves_toward_stop(alpha: ArrayLike, params: 'RigidJawParams',
                      model: str = 'paper') -> NDArray[np.bool_]:
    """
    Test whether link 7 at angle alpha pushes a cylinder toward the stop S, elementwise.

    ``'paper'``: eq. (11) with P3 = 0, ``P1 - k_f f2 P2 > 0``, i.e. ``tan(alpha) > k_f f2`` (the
    printed ``P2 f2 - P3 f3`` should be a sum, see docs/theory/README.md; with P3 = 0 both
    agree). ``'coulomb'``: alpha above :func:`cylinder_locking_angle` of f2 and f7.

    :param alpha: angle(s) of link 7, rad
    :param params: the design (uses k_f and f2; f7 for ``'coulomb'``)
    :param model: one of :data:`MODELS`
    :return: bool array of the shape of ``alpha``
    """
    alpha = np.asarray(alpha, dtype=np.float64)
    if model == 'paper':
        return np.tan(alpha) > params.k_f * params.f2
    return alpha > lower_bound(params, model)


def normal_force(m_act: ArrayLike, pressure_angle: ArrayLike, a: ArrayLike, R: ArrayLike,
                 alpha: ArrayLike, params: 'RigidJawParams') -> NDArray[np.float64]:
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


# (II) the angle of link 7 on a cylinder: eqs. 15-17 -------------------------------------------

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


def alpha_cur(a: ArrayLike, R: ArrayLike, params: 'RigidJawParams') -> NDArray[np.float64]:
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


def a_line(alpha: float, params: 'RigidJawParams') -> tuple[float, float]:
    """
    Return eq. (16) at a constant angle as ``(intercept, slope)``: ``a = intercept + slope R``.

    ``a = H cot(alpha) - b1 + (c - h) / sin(alpha) - (1 + cot(alpha) + 1 / sin(alpha)) R``.
    Example: at alpha_min of the paper's design, a = 168.23 mm - 8.8202 R; at the two-face bound
    22.62 deg (the line 16'), a = 97.00 mm - 6.0000 R.

    :param alpha: the angle of link 7 in rad, in (0, pi/2)
    :param params: the design
    :return: intercept in m, slope (dimensionless, negative)
    """
    check_finite(alpha, 'alpha')
    if not 0.0 < alpha < math.pi / 2.0:
        raise ValueError(f'alpha must lie in (0, pi/2) rad, got {alpha!r}')
    cot, inv_sin = 1.0 / math.tan(alpha), 1.0 / math.sin(alpha)
    intercept = params.H * cot - params.b1 + (params.c - params.h) * inv_sin
    return intercept, -(1.0 + cot + inv_sin)


def radius_at_stop(alpha_fin: float, params: 'RigidJawParams') -> float:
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


# (III) clamping an equilateral prism ----------------------------------------------------------

def alpha_cur_prism(a: ArrayLike, d: ArrayLike, params: 'RigidJawParams') -> NDArray[np.float64]:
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


def prism_no_upset(alpha: ArrayLike, params: 'RigidJawParams') -> NDArray[np.bool_]:
    """
    Test the prism's no-upset condition ``tan(alpha) < k_b sqrt(3)`` elementwise.

    :param alpha: angle(s) of link 7, rad (alpha_fin or alpha_cur)
    :param params: the design (uses k_b)
    :return: bool array of the shape of ``alpha``
    """
    return np.tan(np.asarray(alpha, dtype=np.float64)) < params.k_b * math.sqrt(3.0)
