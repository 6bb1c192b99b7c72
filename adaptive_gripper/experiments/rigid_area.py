"""
The rigid jaw in the physics simulation against its analytic adaptivity area (Fig. 6).

A grid of cylinders (radius R, initial gap a to the basing stop S, one length l and yaw psi) is
grasped one by one by the simulated rigid jaw of Section 3.1 (``create_simulation('rigid')`` and
:func:`~adaptive_gripper.experiments.run.run_grasp`: link 7 driven by the DC motor until the grasp
controller says located or names a failure). Each outcome is compared with the analytic prediction
:func:`~adaptive_gripper.theory.rigid_jaw.inside` and with the area corrected for friction on link
7's face (its ``'coulomb'`` model), and each point gets its signed distance to the boundary of
:func:`~adaptive_gripper.theory.rigid_jaw.adaptivity_polygon` and the list of analytic conditions
it breaks, so that disagreements far from the boundary can be traced to the condition (and the
mechanics behind it) that the simulation does not reproduce.

Nothing here decides an outcome: the simulation does. Units are SI (m, rad) in the data; the
figure and the printed summaries use mm and degrees, as the paper does.
"""

from dataclasses import asdict
import math
from pathlib import Path
import time
from typing import Callable, Sequence

from adaptive_gripper.control.grasp import GraspConfig
from adaptive_gripper.experiments.rigid_area_results import PointResult, SweepResult
from adaptive_gripper.experiments.run import run_grasp
from adaptive_gripper.experiments.sweep import parse_row, run_sweep
from adaptive_gripper.experiments.sweep_spec import expand, load_spec
from adaptive_gripper.hardware.design import load_config
from adaptive_gripper.parts import make_part, PRESET_LENGTH
from adaptive_gripper.sim.backend import create_simulation, SimulatedGripper
from adaptive_gripper.theory.jaw_area import adaptivity_polygon, inside
from adaptive_gripper.theory.jaw_design import RigidJawParams, TO_MM
from adaptive_gripper.theory.jaw_equations import alpha_cur
from adaptive_gripper.theory.jaw_regions import region, signed_distance, violated_conditions
import numpy as np
from numpy.typing import ArrayLike, NDArray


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
        predicted_coulomb=bool(inside(R, a, length, params, model='coulomb')),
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
    :return: a specification for :func:`~adaptive_gripper.experiments.sweep.load_spec`
    """
    parameters: dict = {'part.radius': [float(r) for r in np.asarray(radii).reshape(-1)],
                        'offset': [float(a) for a in np.asarray(gaps).reshape(-1)]}
    if config is not None:
        parameters.update({f'grasp.{name}': [value] for name, value in asdict(config).items()})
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

    The grasps run on the sweep engine (:mod:`adaptive_gripper.experiments.sweep`) from the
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
