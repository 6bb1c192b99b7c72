"""
The rigid jaw in the physics simulation against its analytic adaptivity area (Fig. 6).

A grid of cylinders (radius R, initial gap a to the basing stop S, one length l and yaw psi) is
grasped one by one by the simulated rigid jaw of Section 3.1 (``create_simulation('rigid')``
and :func:`~adaptive_gripper.sim.run.run_grasp`: link 7 driven by the DC motor until the grasp
controller says located or names a failure). Each outcome is compared with the analytic
prediction :func:`~adaptive_gripper.theory.rigid_jaw.inside` and with the area corrected for
friction on link 7's face (:func:`coulomb_inside`), and each point gets its signed
distance to the boundary of :func:`~adaptive_gripper.theory.rigid_jaw.adaptivity_polygon` and
the list of analytic conditions it breaks, so that disagreements far from the boundary can be
traced to the condition (and the mechanics behind it) that the simulation does not reproduce.

Nothing here decides an outcome: the simulation does. Units are SI (m, rad) in the data; the
figure and the printed summaries use mm and degrees, as the paper does.
"""

from dataclasses import asdict, dataclass, field
import math
from pathlib import Path
import time
from typing import Callable, Optional, Sequence

from adaptive_gripper import figures
from adaptive_gripper.grasp import GraspConfig
from adaptive_gripper.parts import make_part, PRESET_LENGTH
from adaptive_gripper.sim.backend import create_simulation, SimulatedGripper
from adaptive_gripper.sim.model import load_config
from adaptive_gripper.sim.run import run_grasp
from adaptive_gripper.sim.sweep import expand, load_spec, parse_row, run_sweep
from adaptive_gripper.theory.rigid_jaw import (a_line, adaptivity_polygon, alpha_bounds,
                                               alpha_cur, inside, long_position_ok, radius_min,
                                               RigidJawParams)
import numpy as np
from numpy.typing import ArrayLike, NDArray


#: Metres to millimetres (the figures and reports are in mm, the code in SI units).
TO_MM = 1000.0
#: File name of the overlay figure.
AGREEMENT_FILE = 'rigid_area_agreement.png'
#: File name of the location-time figure.
TIMES_FILE = 'rigid_area_location_time.png'
#: A disagreement this many grid steps or fewer from the boundary counts as near it.
NEAR_STEPS = 1.5

# Names of the analytic conditions a point can break (see :func:`violated_conditions`).
LENGTH = 'eq9_length'
LEFT_EDGE = 'R_min'
TOP_LINE = 'eq16_alpha_min'
STROKE = 'a_max'
NEGATIVE_GAP = 'a<0'


def coulomb_alpha_min(params: RigidJawParams) -> float:
    """
    Return the least angle of link 7 that slides a cylinder toward S, friction on both faces.

    Eqs. (11)-(14) balance link 7's push against the base friction only; with friction f7 on
    link 7's face as well (``params.f7``, f1 by default) the cylinder self-locks below the
    theory's ``'coulomb'`` lower bound (22.62 deg for the paper's example), which replaces
    ``arctan(k_f f2)`` as the top edge of the area (line 16').
    """
    return alpha_bounds(params, 'coulomb')[0]


def coulomb_inside(R: ArrayLike, a: ArrayLike, length: float,
                   params: RigidJawParams) -> NDArray[np.bool_]:
    """Test whether a cylinder (R, l) at the gap a lies in the corrected adaptivity area."""
    return inside(R, a, length, params, model='coulomb')


def coulomb_polygon(length: float, params: RigidJawParams) -> NDArray[np.float64]:
    """Return the corrected area at length l as a polygon ``[[R, a], ...]`` in m (K = 0: none)."""
    return adaptivity_polygon(length, params, model='coulomb')


#: Regions of the (R, a) plane at psi = 0, for the agreement per region (see :func:`region`).
REGIONS = ('inside_both', 'between_lines', 'above_lines', 'left_of_R_min', 'beyond_a_max')


def region(R: float, a: float, length: float, params: RigidJawParams) -> str:
    """
    Return the region of a point, one of :data:`REGIONS`.

    Inside both areas, between the lines (16) and (16') (inside the paper's area only), above
    both lines, left of R_min, or beyond a_max (right of R_min).
    """
    if R < float(radius_min(length, params)) - 1e-12:
        return 'left_of_R_min'
    if a > params.a_max + 1e-12:
        return 'beyond_a_max'
    if bool(coulomb_inside(R, a, length, params)):
        return 'inside_both'
    return 'between_lines' if bool(inside(R, a, length, params)) else 'above_lines'


@dataclass(frozen=True)
class PointResult:
    """
    One grid point: the analytic prediction and the simulated grasp.

    :param R: cylinder radius, m
    :param a: initial gap between the part and the stop S, m
    :param predicted: the analytic area contains the point (``inside``)
    :param success: the simulated grasp located the part
    :param error: the simulated failure's name ('' on success): 'stalled', 'no_contact', ...
    :param location_time: first contact until located, s (None on failure)
    :param sim_time: simulated time of the grasp, s
    :param wall_time: wall-clock time to simulate the point (spawn, settle, grasp), s
    :param cpu_time: CPU time of this process for the point, s
    :param alpha_start: angle of link 7 at the first contact from eq. (15), rad (nan: none)
    :param distance: signed distance to the area's boundary in the (R, a) plane, m (> 0 inside)
    :param grid_distance: the same distance measured in grid steps (R and a scaled by their
        grid spacing), dimensionless
    :param violated: the analytic conditions the point breaks (empty inside the area)
    :param predicted_coulomb: the corrected area (:func:`coulomb_inside`) contains the point
    :param region: the point's region (:data:`REGIONS`)
    """

    R: float
    a: float
    predicted: bool
    success: bool
    error: str
    location_time: Optional[float]
    sim_time: float
    wall_time: float
    cpu_time: float
    alpha_start: float
    distance: float
    grid_distance: float
    violated: tuple[str, ...] = ()
    predicted_coulomb: bool = False
    region: str = ''

    @property
    def agree(self) -> bool:
        """Whether the simulated outcome is the analytic prediction."""
        return self.predicted == self.success

    @property
    def agree_coulomb(self) -> bool:
        """Whether the simulated outcome is the corrected area's prediction."""
        return self.predicted_coulomb == self.success

    def as_dict(self) -> dict:
        """Return the point as plain JSON-ready values (SI units)."""
        return {'R': self.R, 'a': self.a, 'predicted': self.predicted, 'success': self.success,
                'agree': self.agree, 'error': self.error, 'location_time': self.location_time,
                'sim_time': self.sim_time, 'wall_time': self.wall_time,
                'cpu_time': self.cpu_time,
                'alpha_start_deg': (math.degrees(self.alpha_start)
                                    if math.isfinite(self.alpha_start) else None),
                'distance': self.distance, 'grid_distance': self.grid_distance,
                'violated': list(self.violated), 'predicted_coulomb': self.predicted_coulomb,
                'agree_coulomb': self.agree_coulomb, 'region': self.region}


@dataclass(frozen=True)
class SweepResult:
    """
    A whole sweep over a grid of (R, a) at one length and yaw.

    :param length: part length l, m
    :param yaw: initial yaw psi of the part, rad
    :param radii: the grid's radii, m, shape (NR,)
    :param gaps: the grid's gaps a, m, shape (NA,)
    :param params: the rigid-jaw design the prediction uses (the simulation's own)
    :param points: one :class:`PointResult` per grid point, radius-major
    :param face_friction: the simulation's friction factor between link 7 and the part (the
        product pybullet applies), None when unknown
    :param solver_iterations: the physics solver's iterations per step (0: unknown)
    """

    length: float
    yaw: float
    radii: NDArray[np.float64]
    gaps: NDArray[np.float64]
    params: RigidJawParams
    points: list[PointResult] = field(default_factory=list)
    face_friction: Optional[float] = None
    solver_iterations: int = 0

    @property
    def agreement(self) -> float:
        """Return the fraction of points whose simulated outcome is the prediction."""
        return sum(p.agree for p in self.points) / len(self.points) if self.points else math.nan

    @property
    def disagreements(self) -> list[PointResult]:
        """Return the points where simulation and prediction differ."""
        return [p for p in self.points if not p.agree]

    @property
    def locking_angle(self) -> Optional[float]:
        """
        Return the contact angle of link 7 below which the cylinder can self-lock, rad.

        A cylinder held only by the guide (friction f2) and link 7's face (friction mu7) is a
        two-force body in a jam: both forces lie on the line from its base contact to the face
        contact, at alpha / 2 from each normal; static friction can hold that while
        ``tan(alpha / 2) <= min(f2, mu7)``. None when mu7 is unknown or zero (it rolls).
        """
        if not self.face_friction:
            return None
        return 2.0 * math.atan(min(self.params.f2, self.face_friction))

    def far_disagreements(self, steps: float = NEAR_STEPS) -> list[PointResult]:
        """Return the disagreements more than ``steps`` grid steps from the boundary."""
        return [p for p in self.disagreements if abs(p.grid_distance) > steps]

    def summary(self) -> dict:
        """
        Return the sweep's numbers (JSON-ready; lengths in m, angles in degrees).

        Keys: counts, the agreement fraction, the disagreements by kind (predicted inside but
        failed, with the failure names; predicted outside but located, with the conditions they
        break), their distances to the boundary, the simulated critical angle of link 7 (see
        :func:`simulated_alpha_min`) and the time per point.
        """
        points = self.points
        disagree = self.disagreements
        far = self.far_disagreements()
        false_fail = [p for p in disagree if p.predicted]
        false_success = [p for p in disagree if not p.predicted]
        causes: dict[str, int] = {}
        for point in false_success:
            for name in point.violated:
                causes[name] = causes.get(name, 0) + 1
        failures: dict[str, int] = {}
        for point in false_fail:
            failures[point.error] = failures.get(point.error, 0) + 1
        walls = np.array([p.wall_time for p in points])
        cpus = np.array([p.cpu_time for p in points])
        sims = np.array([p.sim_time for p in points])
        critical = simulated_alpha_min(self)
        locking = self.locking_angle
        below, above = [], []
        for point in points:
            if point.success and point.location_time is not None and locking is not None:
                (below if point.alpha_start < locking else above).append(point.location_time)
        right = [p for p in points if p.region != 'left_of_R_min']
        regions = {}
        for name in REGIONS:
            chosen = [p for p in points if p.region == name]
            regions[name] = {'points': len(chosen), 'located': sum(p.success for p in chosen),
                             'agree_paper': sum(p.agree for p in chosen),
                             'agree_coulomb': sum(p.agree_coulomb for p in chosen)}
        return {
            'length': self.length, 'yaw': self.yaw, 'points': len(points),
            'coulomb_alpha_min_deg': math.degrees(coulomb_alpha_min(self.params)),
            'predicted_inside_coulomb': sum(p.predicted_coulomb for p in points),
            'agreement_coulomb': (sum(p.agree_coulomb for p in points) / len(points)
                                  if points else math.nan),
            'right_of_R_min': len(right),
            'agreement_right_paper': (sum(p.agree for p in right) / len(right) if right
                                      else math.nan),
            'agreement_right_coulomb': (sum(p.agree_coulomb for p in right) / len(right)
                                        if right else math.nan),
            'regions': regions,
            'solver_iterations': self.solver_iterations, 'face_friction': self.face_friction,
            'R_grid': [float(self.radii[0]), float(self.radii[-1]), len(self.radii)],
            'a_grid': [float(self.gaps[0]), float(self.gaps[-1]), len(self.gaps)],
            'predicted_inside': sum(p.predicted for p in points),
            'simulated_success': sum(p.success for p in points),
            'agreement': self.agreement, 'disagreements': len(disagree),
            'near_disagreements': len(disagree) - len(far), 'far_disagreements': len(far),
            'near_steps': NEAR_STEPS,
            'inside_but_failed': len(false_fail), 'failures_inside': failures,
            'outside_but_located': len(false_success), 'conditions_broken': causes,
            'max_distance_mm': max((abs(p.distance) * TO_MM for p in disagree), default=0.0),
            'max_grid_distance': max((abs(p.grid_distance) for p in disagree), default=0.0),
            'alpha_min_deg': math.degrees(alpha_bounds(self.params)[0]),
            'alpha_friction_deg': math.degrees(math.atan(self.params.f2)),
            'simulated_alpha_min_deg': (math.degrees(float(np.median(critical)))
                                        if len(critical) else None),
            'locking_angle_deg': math.degrees(locking) if locking is not None else None,
            'located_below_locking': len(below),
            'median_location_time_below_locking': (float(np.median(below)) if below
                                                   else None),
            'median_location_time_above_locking': (float(np.median(above)) if above
                                                   else None),
            'wall_time_per_point': float(walls.mean()) if len(walls) else math.nan,
            'cpu_time_per_point': float(cpus.mean()) if len(cpus) else math.nan,
            'sim_time_per_point': float(sims.mean()) if len(sims) else math.nan,
        }


ProgressCallback = Callable[[int, int, PointResult], None]


Axes = tuple[NDArray[np.float64], NDArray[np.float64]]


def grid_axes(r_range: Sequence[float], a_range: Sequence[float]) -> Axes:
    """
    Return the grid's radii and gaps from ``(first, last, step)`` triples, m.

    Example: ``grid_axes((0.002, 0.022, 0.001), (0.0, 0.115, 0.005))`` gives 21 radii and 24
    gaps. The last value is included when it lies on the step.

    :param r_range: (first R, last R, step) in m; R > 0
    :param a_range: (first a, last a, step) in m; a >= 0
    :return: (radii (NR,), gaps (NA,)) in m
    :raises ValueError: naming the range that is not three finite numbers with a positive step
        and first <= last, or a radius <= 0, or a negative gap
    """
    axes = []
    for name, values in (('R', r_range), ('a', a_range)):
        try:
            first, last, step = (float(v) for v in values)
        except (TypeError, ValueError):
            raise ValueError(f'{name} range must be three numbers (first, last, step), '
                             f'got {values!r}') from None
        if not all(math.isfinite(v) for v in (first, last, step)):
            raise ValueError(f'{name} range must be finite, got {values!r}')
        if step <= 0 or last < first:
            raise ValueError(f'{name} range needs a positive step and first <= last, '
                             f'got {values!r}')
        count = int(math.floor((last - first) / step + 1e-9)) + 1
        axes.append(first + step * np.arange(count))
    if axes[0][0] <= 0:
        raise ValueError(f'R range must start above 0 m, got {axes[0][0]}')
    if axes[1][0] < 0:
        raise ValueError(f'a range must not start below 0 m, got {axes[1][0]}')
    return axes[0], axes[1]


def signed_distance(R: ArrayLike, a: ArrayLike, polygon: NDArray[np.float64],
                    scale: tuple[float, float] = (1.0, 1.0)) -> NDArray[np.float64]:
    """
    Return the signed distance of points to the boundary of a convex polygon in the (R, a) plane.

    :param R: radii, m (any shape, broadcast with ``a``)
    :param a: gaps, m
    :param polygon: convex polygon ``[[R, a], ...]`` in m, counter-clockwise, shape (K, 2), as
        from :func:`~adaptive_gripper.theory.rigid_jaw.adaptivity_polygon`; K = 0: no area
    :param scale: units of R and a to measure in (m per unit); (1, 1): metres; the grid steps:
        grid steps
    :return: distance in those units, positive inside, negative outside (-inf without an area)
    """
    r = np.asarray(R, dtype=np.float64) / scale[0]
    g = np.asarray(a, dtype=np.float64) / scale[1]
    r, g = np.broadcast_arrays(r, g)
    if len(polygon) == 0:
        return np.full(r.shape, -np.inf)
    corners = np.asarray(polygon, dtype=np.float64) / np.asarray(scale)
    start, end = corners, np.roll(corners, -1, axis=0)
    point = np.stack([r, g], axis=-1)[..., None, :]
    edge = end - start
    rel = point - start
    # Clamp the projection onto each edge to the segment, then take the nearest edge.
    t = np.clip((rel * edge).sum(-1) / (edge * edge).sum(-1), 0.0, 1.0)
    nearest = np.linalg.norm(rel - t[..., None] * edge, axis=-1).min(axis=-1)
    cross = edge[..., 0] * rel[..., 1] - edge[..., 1] * rel[..., 0]
    within = np.all(cross >= 0.0, axis=-1)
    return np.where(within, nearest, -nearest)


def violated_conditions(R: float, a: float, length: float,
                        params: RigidJawParams) -> tuple[str, ...]:
    """
    Return the analytic conditions that a cylinder (R, l) starting at the gap a breaks.

    Names: ``eq9_length`` (l outside (9)), ``R_min`` (left of the area: (10) with d = 2 R, or
    (17) at alpha_max), ``eq16_alpha_min`` (above the line (16) at alpha_min: link 7 would
    meet the part at an angle below ``arctan(k_f f2)``), ``a_max`` (beyond the stroke the
    design asks for), ``a<0``. Empty when the point is inside.

    :param R: radius, m
    :param a: gap, m
    :param length: part length, m
    :param params: the design
    :return: the names, in the order above
    """
    intercept, slope = a_line(alpha_bounds(params)[0], params)
    tol = 1e-12
    broken = []
    if not bool(long_position_ok(length, params)):
        broken.append(LENGTH)
    if R < float(radius_min(length, params)) - tol:
        broken.append(LEFT_EDGE)
    if a > intercept + slope * R + tol:
        broken.append(TOP_LINE)
    if a > params.a_max + tol:
        broken.append(STROKE)
    if a < -tol:
        broken.append(NEGATIVE_GAP)
    return tuple(broken)


def simulate_point(gripper: SimulatedGripper, R: float, a: float, length: float,
                   params: RigidJawParams, yaw: float = 0.0,
                   scale: tuple[float, float] = (1.0, 1.0),
                   config: 'GraspConfig | None' = None) -> PointResult:
    """
    Grasp one cylinder in the simulated rigid jaw and compare with the analytic area.

    :param gripper: a rigid-design simulation (``create_simulation('rigid')``), reused: each
        grasp resets it
    :param R: cylinder radius, m
    :param a: initial gap between the part and the stop S, m
    :param length: part length l, m
    :param params: the design behind the simulation (for the prediction)
    :param yaw: initial yaw psi, rad
    :param scale: grid spacing (R step, a step) in m, for :attr:`PointResult.grid_distance`
    :param config: grasp configuration (None: the defaults)
    :return: the point's result
    :raises ValueError: a part or placement the simulated jaw cannot take (from ``run_grasp``)
    """
    part = make_part(shape='cylinder', radius=R, length=length)
    wall, cpu = time.perf_counter(), time.process_time()
    run = run_grasp(gripper, part, 'basic', a, yaw, config=config or GraspConfig())
    wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
    return _point_result(float(R), float(a), length, params, scale, success=bool(run.success),
                         error=run.error, location_time=run.location_time,
                         sim_time=run.sim_time, wall_time=wall, cpu_time=cpu)


def _point_result(R: float, a: float, length: float, params: RigidJawParams,
                  scale: tuple[float, float], **outcome) -> PointResult:
    """Return a point's result: the simulated ``outcome`` beside both analytic predictions."""
    polygon = adaptivity_polygon(length, params)
    return PointResult(
        R=R, a=a, predicted=bool(inside(R, a, length, params)),
        alpha_start=float(alpha_cur(a, R, params)),
        distance=float(signed_distance(R, a, polygon)),
        grid_distance=float(signed_distance(R, a, polygon, scale)),
        violated=violated_conditions(R, a, length, params),
        predicted_coulomb=bool(coulomb_inside(R, a, length, params)),
        region=region(R, a, length, params), **outcome)


def check_grid(radii: NDArray[np.float64], gaps: NDArray[np.float64], length: float,
               gripper: SimulatedGripper, yaw: float = 0.0) -> None:
    """
    Check that every grid point fits the simulated jaw before anything is run.

    :raises ValueError: naming the largest radius, gap, the length or the yaw the jaw cannot
        take
    """
    if not (math.isfinite(yaw) and abs(yaw) < math.pi / 4):
        raise ValueError(f'yaw {yaw} rad: parts are spawned with |psi| < pi/4')
    reach = gripper.reach
    if 2.0 * float(np.max(radii)) > reach.max_height:
        raise ValueError(f'R up to {np.max(radii) * TO_MM:.1f} mm: the open jaw clears cylinders '
                         f'up to R = {reach.max_height / 2 * TO_MM:.1f} mm')
    if float(np.max(gaps)) > reach.max_offset:
        raise ValueError(f'a up to {np.max(gaps) * TO_MM:.1f} mm: the guide takes gaps up to '
                         f'{reach.max_offset * TO_MM:.1f} mm')
    if not (math.isfinite(length) and 0.0 < length <= reach.max_length):
        raise ValueError(f'length {length * TO_MM:.1f} mm: parts between the walls must be '
                         f'in (0, {reach.max_length * TO_MM:.1f}] mm')


#: The validation's grid as a sweep specification (``adaptive-gripper sweep`` runs it too).
SPEC_FILE = 'sweeps/rigid_area.yaml'


def grid_spec(radii: ArrayLike, gaps: ArrayLike, length: float, yaw: float = 0.0,
              config: 'GraspConfig | None' = None) -> dict:
    """
    Return the sweep specification of a grid of cylinders in the rigid jaw (radius-major).

    :param radii: radii, m, shape (NR,)
    :param gaps: gaps a, m, shape (NA,)
    :param length: part length l, m
    :param yaw: initial yaw psi, rad
    :param config: grasp configuration (None: the driver's); its values become ``grasp.*``
        parameters of one value each
    :return: a specification for :func:`~adaptive_gripper.sim.sweep.load_spec`
    """
    parameters: dict = {'part.radius': [float(r) for r in np.asarray(radii).reshape(-1)],
                        'offset': [float(a) for a in np.asarray(gaps).reshape(-1)]}
    if config is not None:
        parameters.update({f'grasp.{name}': [float(value)]
                           for name, value in asdict(config).items()})
    return {'design': 'rigid', 'parts': [{'shape': 'cylinder', 'radius': 0.01,
                                          'length': float(length)}],
            'schemes': ['basic'], 'yaws': [float(yaw)], 'parameters': parameters}


def spec_grid(spec: dict) -> tuple[NDArray[np.float64], NDArray[np.float64], float, float]:
    """
    Return the (radii, gaps, length, yaw) of a rigid-area specification (as :func:`grid_spec`).

    :param spec: a loaded specification (``load_spec``) of one cylinder length and one yaw
        that varies ``part.radius`` and ``offset``
    :raises ValueError: the specification is not such a grid
    """
    points = expand(spec)
    if spec['design'] != 'rigid' or len(spec['parts']) != 1 or len(spec['yaws']) != 1:
        raise ValueError('a rigid-area sweep needs the rigid design, one part and one yaw')
    if not {'part.radius', 'offset'} <= set(spec['parameters']):
        raise ValueError('a rigid-area sweep varies part.radius and offset')
    radii = np.array(sorted({p['parameters']['part.radius'] for p in points}))
    gaps = np.array(sorted({p['offset'] for p in points}))
    length = float(spec['parts'][0].get('length') or PRESET_LENGTH)
    return radii, gaps, length, float(spec['yaws'][0])


def sweep(radii: ArrayLike, gaps: ArrayLike, length: float, yaw: float = 0.0,
          gripper: 'SimulatedGripper | None' = None, config: 'GraspConfig | None' = None,
          progress: 'ProgressCallback | None' = None,
          sim_config: 'dict | str | None' = None, workers: int = 1) -> SweepResult:
    """
    Simulate every (R, a) of a grid with the rigid jaw and compare with the analytic area.

    The grasps run on the sweep engine (:mod:`adaptive_gripper.sim.sweep`) from the
    specification of :func:`grid_spec`.

    :param radii: radii, m, shape (NR,), increasing
    :param gaps: gaps a, m, shape (NA,), increasing
    :param length: part length l, m
    :param yaw: initial yaw psi of every part, rad
    :param gripper: a rigid-design simulation of ``sim_config`` to run every point on in this
        process (None: the engine builds its own, on ``workers`` processes)
    :param config: grasp configuration (None: the driver's defaults)
    :param progress: called after each point with (index from 1, total, result)
    :param sim_config: simulation configuration (a dict or a YAML path as
        ``config/sim_rigid.yaml``; None: the packaged one)
    :param workers: local processes for the engine (without ``gripper``)
    :return: the sweep, points radius-major
    :raises ValueError: a grid the jaw cannot take (checked before the first grasp)
    """
    radii = np.asarray(radii, dtype=np.float64).reshape(-1)
    gaps = np.asarray(gaps, dtype=np.float64).reshape(-1)
    if len(radii) == 0 or len(gaps) == 0:
        raise ValueError('the grid needs at least one radius and one gap')
    base = (sim_config if isinstance(sim_config, dict)
            else load_config(sim_config, 'rigid'))
    spec = load_spec(grid_spec(radii, gaps, length, yaw, config), base=base)
    return run_spec(spec, gripper=gripper, progress=progress, workers=workers)


def run_spec(spec: dict, out: 'str | Path | None' = None, workers: int = 1,
             scheduler: 'str | None' = None, gripper: 'SimulatedGripper | None' = None,
             progress: 'ProgressCallback | None' = None) -> SweepResult:
    """
    Run a rigid-area specification on the sweep engine and compare with the analytic area.

    :param spec: a loaded specification (see :func:`spec_grid`)
    :param out: the engine's CSV (resumed if it exists), or None
    :param workers: local processes
    :param scheduler: a Dask scheduler address, or None
    :param gripper: a simulation to run every point on in this process, or None
    :param progress: called after each new point with (points done, total, result)
    :return: the sweep, points radius-major (resumed points have no wall or CPU time: nan)
    :raises ValueError: a grid the jaw cannot take (checked before the first grasp)
    """
    radii, gaps, length, yaw = spec_grid(spec)
    own = gripper is None
    sim = create_simulation('rigid', spec['_base']) if own else gripper
    try:
        if sim.design != 'rigid':
            raise ValueError(f'the sweep needs the rigid design, got {sim.design!r}')
        check_grid(radii, gaps, length, sim, yaw)
        params = sim.model.extra['params']
        friction = sim.model.friction
        iterations = sim.model.settings.solver_iterations
    finally:
        if own:
            sim.close()
    scale = (_spacing(radii), _spacing(gaps))

    def point(row: dict) -> PointResult:
        row = parse_row(row)
        return _point_result(
            float(row['part.radius']), float(row['offset']), length, params, scale,
            success=bool(row['success']), error=row['error'] or '',
            location_time=row['location_time'], sim_time=float(row['sim_time']),
            wall_time=row.get('wall_time', math.nan), cpu_time=row.get('cpu_time', math.nan))

    def report(done: int, total: int, _elapsed: float, row: dict) -> None:
        if progress is not None:
            progress(done, total, point(row))

    rows = run_sweep(spec, out, workers=workers, scheduler=scheduler, progress=report,
                     gripper=gripper)
    return SweepResult(length=float(length), yaw=float(yaw), radii=radii, gaps=gaps,
                       params=params, points=[point(row) for row in rows],
                       # pybullet multiplies the two bodies' friction factors.
                       face_friction=friction['link_7'] * friction['part'],
                       solver_iterations=iterations)


def _spacing(values: NDArray[np.float64]) -> float:
    """Return a grid axis' step (1 mm for a single value), m."""
    return float(np.min(np.diff(values))) if len(values) > 1 else 1e-3


def simulated_alpha_min(result: SweepResult) -> NDArray[np.float64]:
    """
    Estimate the smallest angle of link 7 at first contact that still locates, per radius.

    For each radius whose column starts with a success at the smallest gap, the top of that
    unbroken run of successes and the next gap up bracket the simulated edge; eq. (15) gives
    link 7's contact angle at their midpoint. The analytic edge is ``arctan(k_f f2)`` (line 16).

    :param result: a sweep
    :return: one angle per qualifying radius, rad (columns that never fail are left out)
    """
    angles = []
    count = len(result.gaps)
    for column in range(len(result.radii)):
        points = result.points[column * count:(column + 1) * count]
        if len(points) < count or not points[0].success:
            continue
        run = next((k for k, point in enumerate(points) if not point.success), None)
        if run is None:
            continue
        middle = 0.5 * (points[run - 1].a + points[run].a)
        angle = float(alpha_cur(middle, points[run].R, result.params))
        if math.isfinite(angle):
            angles.append(angle)
    return np.array(angles)


def plot_agreement(result: SweepResult, path: 'str | Path') -> Path:
    """
    Draw the simulated outcomes over the analytic adaptivity polygons; write a PNG.

    The paper's area at the sweep's length is filled; the Fig. 6 polygons at l_min and l_max are
    drawn dashed when they differ from it; the corrected area (:func:`coulomb_polygon`) is
    outlined in red. Circles: located in simulation; crosses: failed. Green: agrees with the
    corrected area's prediction; red: disagrees. Axes in mm.

    :param result: the sweep
    :param path: PNG file to write (its folder must exist)
    :return: the path written
    """
    params = result.params
    summary = result.summary()
    fig, ax = figures.subplots(figsize=(8.0, 6.4), dpi=110)
    polygon = adaptivity_polygon(result.length, params)
    if len(polygon):
        ax.fill(*(polygon * TO_MM).T, color='#cfe3f7', zorder=0,
                label=f'analytic area, l = {result.length * TO_MM:g} mm')
        ax.plot(*(np.vstack([polygon, polygon[:1]]) * TO_MM).T, color='#1f5fa8', lw=1.6)
    for length, style in ((params.l_min, (0, (5, 3))), (params.l_max, (0, (2, 2)))):
        if abs(length - result.length) > 1e-9:
            other = adaptivity_polygon(length, params)
            if len(other):
                ax.plot(*(np.vstack([other, other[:1]]) * TO_MM).T, color='0.35', lw=1.0,
                        linestyle=style, label=f'Fig. 6 area, l = {length * TO_MM:g} mm')
    corrected = coulomb_polygon(result.length, params)
    if len(corrected):
        ax.plot(*(np.vstack([corrected, corrected[:1]]) * TO_MM).T, color='#c0392b', lw=1.6,
                label=f"corrected area (line 16' at arctan f2 + arctan f7 = "
                      f'{math.degrees(coulomb_alpha_min(params)):.1f} deg)')
    groups = {(True, True): ('o', '#2a9d3a', 'located, agrees'),
              (False, True): ('x', '#2a9d3a', 'failed, agrees'),
              (True, False): ('o', '#d62728', 'located, predicted outside'),
              (False, False): ('x', '#d62728', 'failed, predicted inside')}
    for (success, agree), (marker, colour, label) in groups.items():
        chosen = [p for p in result.points
                  if p.success == success and p.agree_coulomb == agree]
        if not chosen:
            continue
        xy = np.array([[p.R, p.a] for p in chosen]) * TO_MM
        ax.scatter(xy[:, 0], xy[:, 1], marker=marker, s=22, color=colour, linewidths=1.2,
                   zorder=3, label=f'{label} ({len(chosen)})')
    span_r = (result.radii[-1] - result.radii[0]) * TO_MM
    span_a = (result.gaps[-1] - result.gaps[0]) * TO_MM
    ax.set_xlim(result.radii[0] * TO_MM - 0.04 * span_r - 0.5, result.radii[-1] * TO_MM
                + 0.04 * span_r + 0.5)
    ax.set_ylim(result.gaps[0] * TO_MM - 0.04 * span_a - 1.0, result.gaps[-1] * TO_MM
                + 0.04 * span_a + 1.0)
    ax.set_xlabel('R, cylinder radius (mm)')
    ax.set_ylabel('a, initial gap to the stop S (mm)')
    ax.set_title(f'Rigid jaw: simulation vs analytic adaptivity area (l = '
                 f'{result.length * TO_MM:g} mm, psi = {math.degrees(result.yaw):g} deg, '
                 f'{result.solver_iterations} solver iterations)\n'
                 f'of {len(result.points)} points {summary["agreement_coulomb"] * 100:.1f} % '
                 f'agree with the corrected area (markers), {result.agreement * 100:.1f} % with '
                 f"the paper's;\nright of R_min {summary['agreement_right_coulomb'] * 100:.1f} "
                 f"% and {summary['agreement_right_paper'] * 100:.1f} %", fontsize=9)
    ax.grid(True, color='0.9', lw=0.6)
    ax.legend(loc='upper right', fontsize=7.5, framealpha=0.92)
    fig.tight_layout()
    target = Path(path)
    fig.savefig(target)
    return target


def plot_location_times(result: SweepResult, path: 'str | Path') -> Path:
    """
    Draw each located point's location time against link 7's angle at first contact; a PNG.

    Shows how the simulated grasp slows down as the contact angle approaches the top edge: the
    analytic ``arctan(k_f f2)`` and the self-locking angle ``2 arctan(min(f2, mu7))`` of a
    cylinder between guide and face (when the simulation's face friction ``mu7`` is known) are
    marked. Points are coloured by R.

    :param result: the sweep
    :param path: PNG file to write (its folder must exist)
    :return: the path written
    """
    located = [p for p in result.points if p.success and p.location_time is not None
               and math.isfinite(p.alpha_start)]
    fig, ax = figures.subplots(figsize=(8.0, 4.8), dpi=110)
    if located:
        angles = np.degrees([p.alpha_start for p in located])
        times = np.array([p.location_time for p in located])
        radii = np.array([p.R for p in located]) * TO_MM
        scatter = ax.scatter(angles, times, c=radii, cmap='viridis', s=16, zorder=3)
        fig.colorbar(scatter, ax=ax, label='R (mm)')
    ax.axvline(math.degrees(alpha_bounds(result.params)[0]), color='#1f5fa8', lw=1.2,
               label=f'arctan(k_f f2) = {math.degrees(alpha_bounds(result.params)[0]):.1f} deg'
                     ' (line 16)')
    locking = result.locking_angle
    if locking is not None:
        ax.axvline(math.degrees(locking), color='#d62728', lw=1.2, linestyle='--',
                   label=f'2 arctan(min(f2, mu7)) = {math.degrees(locking):.1f} deg '
                         '(cylinder self-locks below)')
    ax.set_xlabel('angle of link 7 at first contact, eq. 15 (deg)')
    ax.set_ylabel('simulated location time (s)')
    ax.set_title(f'Rigid jaw, located points of the sweep (l = {result.length * TO_MM:g} mm, '
                 f'solver iterations {result.solver_iterations})', fontsize=10)
    ax.grid(True, color='0.9', lw=0.6)
    ax.legend(loc='upper right', fontsize=8)
    fig.tight_layout()
    target = Path(path)
    fig.savefig(target)
    return target
