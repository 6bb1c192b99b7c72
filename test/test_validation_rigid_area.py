"""
The rigid jaw in simulation against the analytic adaptivity area (Fig. 6) and the corrected one.

Geometry helpers against the paper's polygons and the corrected area, then a handful of simulated
grasps far from the boundary: clearly inside must locate, clearly above the line (16) must fail,
between the lines (16) and (16') (the corrected area's top edge) the part must stay wedged.
Points left of the area (condition 10) or beyond a_max are not used: at psi = 0 their outcome
is not what the analysis is about (docs/sim/rigid_area.md).
"""

import math

from adaptive_gripper.control.grasp import GraspConfig
from adaptive_gripper.experiments.rigid_area import grid_axes, simulate_point, sweep
from adaptive_gripper.plots.rigid_area import plot_agreement, plot_location_times
from adaptive_gripper.sim.backend import create_simulation
from adaptive_gripper.theory.jaw_area import adaptivity_polygon, inside
from adaptive_gripper.theory.jaw_design import load_params
from adaptive_gripper.theory.jaw_equations import alpha_bounds
from adaptive_gripper.theory.jaw_regions import (LEFT_EDGE, NEGATIVE_GAP, region, signed_distance,
                                                 STROKE, TOP_LINE, violated_conditions)
import numpy as np
import pytest

MM = 1e-3
LENGTH = 0.038
# A cylinder the rigid jaw locates is located within about 1 s; one still not located at three
# times that is not (the default timeout of 30 s would only spend the suite's time).
SHORT = GraspConfig(timeout=3.0)


@pytest.fixture(scope='module')
def params():
    return load_params()


@pytest.fixture(scope='module')
def rigid():
    gripper = create_simulation('rigid')
    yield gripper
    gripper.close()


def test_signed_distance_on_the_paper_quadrangle(params) -> None:
    polygon = adaptivity_polygon(0.040, params)  # (4.0, 0), (19.07, 0), (10.0, 80), (4.0, 80)
    corners = signed_distance(polygon[:, 0], polygon[:, 1], polygon)
    np.testing.assert_allclose(corners, 0.0, atol=1e-12)
    # 2 mm right of the left edge, well below the top: 2 mm inside.
    assert signed_distance(6 * MM, 40 * MM, polygon) == pytest.approx(2 * MM)
    # 3 mm left of the left edge, 5 mm below the bottom: outside by the diagonal to the corner.
    assert signed_distance(1 * MM, -5 * MM, polygon) == pytest.approx(-math.hypot(3, 5) * MM)
    # 10 mm above the top edge a = 80 mm.
    assert signed_distance(6 * MM, 90 * MM, polygon) == pytest.approx(-10 * MM)


def test_signed_distance_in_grid_steps_and_without_area(params) -> None:
    polygon = adaptivity_polygon(0.040, params)
    steps = signed_distance(6 * MM, 90 * MM, polygon, scale=(1 * MM, 5 * MM))
    assert steps == pytest.approx(-2.0)
    assert signed_distance(0.01, 0.01, np.zeros((0, 2))) == -np.inf


def test_signed_distance_sign_matches_inside(params) -> None:
    r, a = np.meshgrid(np.linspace(1, 24, 47) * MM, np.linspace(0, 120, 61) * MM)
    distance = signed_distance(r, a, adaptivity_polygon(LENGTH, params))
    clear = np.abs(distance) > 1e-9
    np.testing.assert_array_equal((distance > 0)[clear], inside(r, a, LENGTH, params)[clear])


@pytest.mark.parametrize('radius, gap, expected', [
    (10.0, 30.0, ()),
    (5.0, 30.0, (LEFT_EDGE,)),          # R_min(38 mm) = 7.42 mm from (10)
    (10.0, 100.0, (TOP_LINE, STROKE)),  # line (16) at R = 10 mm: a = 80.0 mm
    (6.0, 90.0, (LEFT_EDGE, STROKE)),   # under the line (115 mm) but beyond a_max
    (18.0, 20.0, (TOP_LINE,)),
    (10.0, -1.0, (NEGATIVE_GAP,)),
])
def test_violated_conditions(params, radius, gap, expected) -> None:
    assert violated_conditions(radius * MM, gap * MM, LENGTH, params) == expected


@pytest.mark.parametrize('first_last_step, message', [
    (((0.002, 0.02), (0, 0.1, 0.01)), 'R range must be three numbers'),
    (((0.002, 0.02, 0.0), (0, 0.1, 0.01)), 'positive step'),
    (((0.02, 0.002, 0.001), (0, 0.1, 0.01)), 'first <= last'),
    (((0.0, 0.02, 0.001), (0, 0.1, 0.01)), 'R range must start above 0'),
    (((0.002, 0.02, 0.001), (-0.01, 0.1, 0.01)), 'a range must not start below 0'),
    (((0.002, float('nan'), 0.001), (0, 0.1, 0.01)), 'R range must be finite'),
])
def test_grid_axes_rejects_bad_ranges(first_last_step, message) -> None:
    with pytest.raises(ValueError, match=message):
        grid_axes(*first_last_step)


def test_grid_axes_includes_the_last_value() -> None:
    radii, gaps = grid_axes((0.002, 0.022, 0.001), (0.0, 0.115, 0.005))
    assert len(radii) == 21 and len(gaps) == 24
    assert radii[-1] == pytest.approx(0.022) and gaps[-1] == pytest.approx(0.115)


# Far from every edge of the area (distances in grid steps of 1 mm x 5 mm are >= 2), and link 7
# meets them at 24.6-28.8 deg: above arctan(k_f f2) = 14.6 deg and above 2 arctan(0.2) = 22.6
# deg, below which a cylinder held between guide and face with friction 0.2 can self-lock.
CLEARLY_INSIDE = [(10.0, 20.0), (12.0, 10.0), (11.0, 25.0)]
# Far above the line (16): link 7 meets the part at 6.5-11.3 deg, well below arctan(k_f f2) = 14.6
# and arctan(f2) = 11.3 deg: the push cannot overcome the friction on the guide.
CLEARLY_ABOVE_LINE = [(10.0, 115.0), (19.0, 60.0), (15.0, 100.0)]


@pytest.mark.slow
@pytest.mark.parametrize('radius, gap', CLEARLY_INSIDE + CLEARLY_ABOVE_LINE)
def test_simulated_outcome_matches_prediction_far_from_the_boundary(
        rigid, params, radius, gap) -> None:
    point = simulate_point(rigid, radius * MM, gap * MM, LENGTH, params,
                           scale=(1 * MM, 5 * MM), config=SHORT)
    assert abs(point.grid_distance) >= 2.0
    assert point.predicted == ((radius, gap) in CLEARLY_INSIDE)
    assert point.success == point.predicted, (
        f'R = {radius} mm, a = {gap} mm: predicted {point.predicted}, simulated '
        f'{point.success} ({point.error})')
    if point.success:
        assert point.location_time is not None and point.location_time > 0
    else:
        assert point.error


def test_the_corrected_bound_and_area(params) -> None:
    # arctan 0.2 + arctan 0.2 (f7 = f1 by default).
    assert math.degrees(alpha_bounds(params, 'coulomb')[0]) == pytest.approx(22.620, abs=1e-3)
    corners = adaptivity_polygon(LENGTH, params, model='coulomb') / MM
    np.testing.assert_allclose(corners, [[7.416, 0.0], [16.167, 0.0], [7.416, 52.503]],
                               atol=1e-3)
    r, a = np.meshgrid(np.linspace(1, 24, 47) * MM, np.linspace(0, 120, 61) * MM)
    corrected = inside(r, a, LENGTH, params, model='coulomb')
    # A part of the paper's area, and the same as its polygon away from the boundary.
    assert not np.any(corrected & ~inside(r, a, LENGTH, params))
    distance = signed_distance(r, a, adaptivity_polygon(LENGTH, params, model='coulomb'))
    clear = np.abs(distance) > 1e-9
    np.testing.assert_array_equal((distance > 0)[clear], corrected[clear])


@pytest.mark.parametrize('radius, gap, expected', [
    (10.0, 20.0, 'inside_both'), (12.0, 40.0, 'between_lines'), (15.0, 60.0, 'above_lines'),
    (5.0, 20.0, 'left_of_R_min'), (8.0, 100.0, 'beyond_a_max')])
def test_regions(params, radius, gap, expected) -> None:
    assert region(radius * MM, gap * MM, LENGTH, params) == expected


# Between the lines (16) and (16'), over 1.5 grid steps inside the paper's edge and 3 deg below
# the corrected bound: the paper says located, Coulomb friction says wedged.
BETWEEN_LINES = [(12.0, 45.0), (10.0, 60.0)]


@pytest.mark.slow
@pytest.mark.parametrize('radius, gap', BETWEEN_LINES)
def test_between_the_lines_the_part_stays_wedged(rigid, params, radius, gap) -> None:
    point = simulate_point(rigid, radius * MM, gap * MM, LENGTH, params,
                           scale=(1 * MM, 5 * MM), config=SHORT)
    assert point.region == 'between_lines' and point.grid_distance > 1.5
    assert math.degrees(point.alpha_start) < math.degrees(alpha_bounds(params, 'coulomb')[0]) - 3.0
    assert point.predicted and not point.predicted_coulomb
    assert not point.success and point.agree_coulomb, point.error


@pytest.mark.slow
def test_sweep_summary_and_figure(rigid, tmp_path) -> None:
    result = sweep([10 * MM, 19 * MM], [30 * MM, 110 * MM], LENGTH, gripper=rigid,
                   config=SHORT)
    assert [(p.R, p.a) for p in result.points] == [
        (10 * MM, 30 * MM), (10 * MM, 110 * MM), (19 * MM, 30 * MM), (19 * MM, 110 * MM)]
    summary = result.summary()
    assert summary['points'] == 4
    assert summary['predicted_inside'] == 1
    # Clear of the area's edges, simulation and theory agree: R = 10 mm at a = 30 mm lies inside
    # and is located; a = 110 mm is beyond a_max, R = 19 mm at 30 mm above the line (16).
    assert [(p.success, p.predicted) for p in result.points] == [
        (True, True), (False, False), (False, False), (False, False)]
    assert [p.region for p in result.points] == [
        'inside_both', 'beyond_a_max', 'above_lines', 'beyond_a_max']
    assert summary['agreement'] == 1.0 and summary['disagreements'] == 0
    assert summary['wall_time_per_point'] > 0
    # Face friction 0.2 x part 1.0 (pybullet multiplies them), f2 = 0.2: 2 atan(0.2).
    assert summary['locking_angle_deg'] == pytest.approx(22.62, abs=0.01)
    assert summary['coulomb_alpha_min_deg'] == pytest.approx(22.62, abs=0.01)
    assert summary['right_of_R_min'] == 4
    assert sum(counts['points'] for counts in summary['regions'].values()) == 4
    for png in (plot_agreement(result, tmp_path / 'agreement.png'),
                plot_location_times(result, tmp_path / 'times.png')):
        assert png.read_bytes()[:8] == b'\x89PNG\r\n\x1a\n'


def test_sweep_rejects_a_grid_the_jaw_cannot_take(rigid) -> None:
    with pytest.raises(ValueError, match='clears cylinders up to'):
        sweep([0.010, 0.030], [0.01], LENGTH, gripper=rigid)
    with pytest.raises(ValueError, match='the guide takes gaps up to'):
        sweep([0.010], [0.5], LENGTH, gripper=rigid)
    with pytest.raises(ValueError, match='at least one radius'):
        sweep([], [0.01], LENGTH, gripper=rigid)
    with pytest.raises(ValueError, match='yaw'):
        sweep([0.010], [0.01], LENGTH, yaw=1.0, gripper=rigid)
