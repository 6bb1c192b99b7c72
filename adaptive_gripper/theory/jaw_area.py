"""
The adaptivity area of the rigid jaw (Fig. 6) and the Section 3.1 analysis of a design.

The area is the set of cylinders (R, l) and initial gaps a that the jaw clamps at the stop S: (9)
holds for l, (10) for d = 2 R, ``0 <= a <= a_max``, and the angle of link 7 stays within the
friction bounds from the start to the stop. Each function takes the friction ``model`` of the
lower bound (see :mod:`adaptive_gripper.theory.jaw_equations`): ``'paper'`` (eq. 14, the default)
or ``'coulomb'`` (friction on both faces). Pure numpy; SI units (m, rad).
"""

from dataclasses import asdict, dataclass
import math
from typing import Optional, TYPE_CHECKING

from adaptive_gripper.theory.jaw_equations import (a_line, alpha_bounds, check_finite,
                                                   check_model, check_positive,
                                                   d_min_for_length, k_ext_psi, k_int_l,
                                                   LENGTH_TOL, long_position_ok, lower_bound,
                                                   psi_max, radius_at_stop)
import numpy as np
from numpy.typing import ArrayLike, NDArray

if TYPE_CHECKING:
    from adaptive_gripper.theory.jaw_design import RigidJawParams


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
    check_positive(d_nom, 'd_nom')
    check_finite(f_ex, 'f_ex')
    check_finite(f_fin, 'f_fin')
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
    check_positive(d_nom, 'd_nom')
    check_finite(d_max, 'd_max')
    check_finite(d_min, 'd_min')
    if d_min > d_max:
        raise ValueError(f'd_min ({d_min}) must not exceed d_max ({d_max})')
    return (d_max - d_min) / d_nom


# The area ------------------------------------------------------------------------------------

def top_line(params: 'RigidJawParams', model: str = 'paper') -> Optional[tuple[float, float]]:
    """
    Return the line bounding the area from above, eq. (16) at the lower bound on alpha.

    ``(intercept, slope)`` of ``a = intercept + slope R``: the line (16) of the paper for
    ``'paper'`` (168.23 mm - 8.8202 R for its design), the line (16') for ``'coulomb'``
    (97.00 mm - 6.0000 R). None when the bounds leave no angle (no cylinder clamps).

    :param params: the design
    :param model: one of :data:`~adaptive_gripper.theory.jaw_equations.MODELS`
    """
    lower, upper = alpha_bounds(params, model)
    if lower >= upper or lower >= math.pi / 2.0:
        return None
    return a_line(lower, params)


def radius_min(l: ArrayLike, params: 'RigidJawParams') -> NDArray[np.float64]:  # noqa: E741
    """
    Return the smallest clampable radius at length l, m (the left edge of the area).

    The larger of: R from (10) with d = 2 R, and R from (17) at alpha_max (beyond it the final
    angle would exceed the upper bound of (14)), and 0. The same in both friction models.

    :param l: part length(s), m
    :param params: the design
    :return: R_min in m, shape of ``l``
    """
    alpha_max = alpha_bounds(params)[1]
    floor = max(radius_at_stop(alpha_max, params), 0.0) if alpha_max < math.pi / 2.0 else 0.0
    return np.maximum(0.5 * d_min_for_length(l, params), floor)


def inside(R: ArrayLike, a: ArrayLike, l: ArrayLike,  # noqa: E741
           params: 'RigidJawParams', model: str = 'paper') -> NDArray[np.bool_]:
    """
    Test whether the jaw clamps a cylinder (R, l) starting at the gap a (the adaptivity area).

    A point is inside when (9) holds for l, (10) for d = 2 R, ``0 <= a <= a_max``, and the angle
    of link 7 stays within the bounds from the start to the stop. Because alpha from (15) falls
    as a or R grows (while the lever arm of eq. 13 is positive), that is ``a`` on or below
    :func:`top_line` and R at or right of (17) at alpha_max: linear tests, no trigonometry per
    point. Boundaries are included, to a 1e-12 m rounding margin, so the polygon's corners test
    inside.

    :param R: cylinder radius (radii), m
    :param a: initial gap(s) between the part and the stop S, m
    :param l: part length(s), m; R, a, l broadcast together
    :param params: the design
    :param model: one of :data:`~adaptive_gripper.theory.jaw_equations.MODELS`
    :return: bool array of the broadcast shape
    """
    check_model(model)
    radius = np.asarray(R, dtype=np.float64)
    gap = np.asarray(a, dtype=np.float64)
    length = np.asarray(l, dtype=np.float64)
    line = top_line(params, model)
    if line is None:
        return np.zeros(np.broadcast(radius, gap, length).shape, dtype=bool)
    intercept, slope = line
    if length.ndim == 0:
        if not long_position_ok(length, params):
            return np.zeros(np.broadcast(radius, gap).shape, dtype=bool)
        left = float(radius_min(length, params))
        ok = radius > 0.0
    else:
        left = radius_min(length, params)
        ok = long_position_ok(length, params) & (radius > 0.0)
    ok = ok & (radius >= left - LENGTH_TOL)
    ok &= gap >= -LENGTH_TOL
    ok &= gap <= params.a_max + LENGTH_TOL
    ok &= gap <= intercept + slope * radius + LENGTH_TOL
    return ok


def adaptivity_polygon(l: float, params: 'RigidJawParams',  # noqa: E741
                       model: str = 'paper') -> NDArray[np.float64]:
    """
    Return the adaptivity area at length l as a convex polygon in the (R, a) plane (Fig. 6).

    The box ``R >= R_min(l)``, ``0 <= a <= a_max`` cut by :func:`top_line`. For the paper's
    design and model: l = 35 mm gives the triangle (10.48, 0), (19.07, 0), (10.48, 75.8) mm;
    l = 40 mm the quadrangle (4.0, 0), (19.07, 0), (10.0, 80), (4.0, 80) mm. The ``'coulomb'``
    model: (10.48, 0), (16.17, 0), (10.48, 34.1) mm and (4.0, 0), (16.17, 0), (4.0, 73.0) mm.

    :param l: part length in m
    :param params: the design
    :param model: one of :data:`~adaptive_gripper.theory.jaw_equations.MODELS`
    :return: vertices ``[[R, a], ...]`` in m, counter-clockwise from (R_min, 0), shape (K, 2);
        K = 0 when the design clamps no cylinder of this length
    :raises ValueError: for a non-finite or non-positive length, or an unknown model
    """
    check_positive(l, 'l')
    check_model(model)
    line = top_line(params, model)
    if line is None or not long_position_ok(l, params):
        return np.zeros((0, 2))
    intercept, slope = line
    left = float(radius_min(l, params))
    right = -intercept / slope  # where the top line meets a = 0: R_max, eq. (17)
    if right <= left:
        return np.zeros((0, 2))
    top_left = intercept + slope * left
    if top_left <= params.a_max:
        corners = [(left, 0.0), (right, 0.0), (left, top_left)]
    else:
        corners = [(left, 0.0), (right, 0.0), ((params.a_max - intercept) / slope, params.a_max),
                   (left, params.a_max)]
    return np.array(corners, dtype=np.float64)


# The analysis --------------------------------------------------------------------------------

@dataclass(frozen=True)
class RigidJawAnalysis:
    """
    The Section 3.1 numbers of a design in one friction model (SI: m, rad; ``*_deg`` in deg).

    :param alpha_min_deg: lower bound on alpha for a cylinder, deg: eq. (14) in the ``'paper'``
        model, ``2 arctan(min(f2, f7))`` in ``'coulomb'``
    :param alpha_max_deg: upper bound of (14), deg
    :param a_line_intercept: the top line, (16) or (16') at alpha_min, ``a = intercept + slope
        R``: intercept, m; None when no angle is left between the bounds
    :param a_line_slope: its slope (dimensionless); None with the intercept
    :param R_min: smallest clampable radius at a = 0, l = l_max, m
    :param R_max: largest clampable radius at a = 0 (eq. 17 at alpha_min), m; None with the line
    :param K_int_R: ``(R_max - R_min) / R_nom``; 0 when nothing clamps
    :param K_ex_a: ``(a_max - 0) / R_nom``
    :param K_int_l: ``(l_max - l_min) / l_max`` (eq. 9)
    :param psi_max_deg: largest axis misalignment at d = 2 R_nom, l = l_max, deg
    :param K_ext_psi: ``2 l tan(psi_max) / d`` at d = 2 R_nom, l = l_max
    :param adaptivity_area: ``[(l, polygon (K, 2) in m)]`` for l_min and l_max
    :param model: the friction model, one of
        :data:`~adaptive_gripper.theory.jaw_equations.MODELS`
    :param alpha_min_prism_deg: lower bound on alpha for the prism of (III), deg (the wedge
        condition ``arctan f2 + arctan f7`` in ``'coulomb'``; eq. 14 in ``'paper'``)
    """

    alpha_min_deg: float
    alpha_max_deg: float
    a_line_intercept: Optional[float]
    a_line_slope: Optional[float]
    R_min: float
    R_max: Optional[float]
    K_int_R: float
    K_ex_a: float
    K_int_l: float
    psi_max_deg: float
    K_ext_psi: float
    adaptivity_area: list
    model: str
    alpha_min_prism_deg: float

    def as_dict(self) -> dict:
        """Return the analysis with the contract's JSON keys (lists, not arrays)."""
        data = asdict(self)
        data['adaptivity_area'] = [{'l': length, 'polygon': polygon.tolist()}
                                   for length, polygon in self.adaptivity_area]
        return data


def analyze(params: 'RigidJawParams', model: str = 'paper') -> RigidJawAnalysis:
    """
    Compute the Section 3.1 analysis of a design (what ``adaptive-gripper analyze`` prints).

    :param params: the design
    :param model: one of :data:`~adaptive_gripper.theory.jaw_equations.MODELS`
    :return: the :class:`RigidJawAnalysis`
    :raises ValueError: for an unknown model
    """
    check_model(model)
    alpha_min, alpha_max = alpha_bounds(params, model)
    line = top_line(params, model)
    r_min = float(radius_min(params.l_max, params))
    r_max = None if line is None else -line[0] / line[1]
    d_nom = 2.0 * params.R_nom
    k_int_r = 0.0 if r_max is None else k_in(r_max, min(r_min, r_max), params.R_nom)
    return RigidJawAnalysis(
        alpha_min_deg=math.degrees(alpha_min), alpha_max_deg=math.degrees(alpha_max),
        a_line_intercept=None if line is None else line[0],
        a_line_slope=None if line is None else line[1], R_min=r_min, R_max=r_max,
        K_int_R=k_int_r, K_ex_a=k_ex(params.a_max, 0.0, params.R_nom), K_int_l=k_int_l(params),
        psi_max_deg=math.degrees(psi_max(d_nom, params.l_max, params.f3)),
        K_ext_psi=k_ext_psi(d_nom, params.l_max, params.f3),
        adaptivity_area=[(length, adaptivity_polygon(length, params, model))
                         for length in (params.l_min, params.l_max)],
        model=model, alpha_min_prism_deg=math.degrees(lower_bound(params, model, 'prism')))
