"""Support matrix, rank, free motions and reactions (Section 2.2, 3-2-1 example of Section 3.2)."""

from adaptive_gripper.theory.supports import (analyze_matrices, analyze_matrix, analyze_supports,
                                              DEFAULT_RTOL, plucker_rows, small_motion)
import numpy as np
import pytest

MM = 1e-3


def scheme_321(b: float, c: float, d: float) -> tuple[np.ndarray, np.ndarray]:
    """Return points and directions of the 3-2-1 scheme of Fig. 9 (paper's frame), m."""
    v = c + d
    points = np.array([[-b, c, 0.0], [-b, v, 0.0], [b, v, 0.0],
                       [-0.03, c, 0.0], [-0.03, v, 0.0], [0.0, 0.0, 0.0]])
    directions = np.array([[0, 0, 1], [0, 0, 1], [0, 0, 1], [1, 0, 0], [1, 0, 0], [0, 1, 0]],
                          dtype=float)
    return points, directions


def matrix_321(b: float, c: float, d: float) -> np.ndarray:
    """Return the support matrix printed in Section 3.2."""
    v = c + d
    return np.array([(0, 0, 1, c, b, 0), (0, 0, 1, v, b, 0), (0, 0, 1, v, -b, 0),
                     (1, 0, 0, 0, 0, -c), (1, 0, 0, 0, 0, -v), (0, 1, 0, 0, 0, 0)], dtype=float)


def wrench_at(point: np.ndarray, force: np.ndarray) -> np.ndarray:
    """Return the wrench [F, p x F] of a force applied at a point."""
    return np.concatenate((force, np.cross(point, force)))


def random_rotation(rng: np.random.Generator) -> np.ndarray:
    """Return a random proper rotation matrix."""
    q, r = np.linalg.qr(rng.normal(size=(3, 3)))
    q = q * np.sign(np.diag(r))
    return q if np.linalg.det(q) > 0 else -q


def projector(rows: np.ndarray) -> np.ndarray:
    """Return the orthogonal projector onto the row space of ``rows``."""
    if rows.shape[0] == 0:
        return np.zeros((6, 6))
    basis = np.linalg.qr(rows.T)[0]
    return basis @ basis.T


TABLE = [(20, 10, 30), (5, 5, 5), (10, 40, 2), (50, 1, 60), (1, 100, 100)]


@pytest.mark.parametrize('b, c, d', TABLE)
def test_321_determinant_and_rank(b: float, c: float, d: float) -> None:
    b, c, d = b * MM, c * MM, d * MM
    result = analyze_matrix(matrix_321(b, c, d), rtol=1e-9)
    assert result.rank == 6 and result.dof == 0 and result.located
    assert result.determinant == pytest.approx(-2.0 * b * d * d, rel=1e-10)
    assert result.free_motions.shape == (0, 6)
    assert np.isfinite(result.condition_number)


@pytest.mark.parametrize('b, c, d', TABLE)
def test_plucker_rows_reproduce_the_printed_matrix(b: float, c: float, d: float) -> None:
    points, directions = scheme_321(b * MM, c * MM, d * MM)
    np.testing.assert_allclose(plucker_rows(points, 3.0 * directions),
                               matrix_321(b * MM, c * MM, d * MM), atol=1e-15)


@pytest.mark.parametrize('b, c, d', [(20, 10, 30), (5, 5, 5), (50, 1, 60)])
def test_321_stage1_slides_along_y(b: float, c: float, d: float) -> None:
    points, directions = scheme_321(b * MM, c * MM, d * MM)
    stage1 = analyze_supports(points[:5], directions[:5])
    assert stage1.rank == 5 and stage1.dof == 1
    np.testing.assert_allclose(stage1.free_motions, [[0, 1, 0, 0, 0, 0]], atol=1e-12)
    assert stage1.determinant == 0.0
    assert analyze_supports(points, directions).rank == 6


def test_321_reactions_positive_under_clamping_force() -> None:
    points, directions = scheme_321(0.02, 0.01, 0.03)
    wrench = wrench_at(np.array([-0.008, 0.03, 0.005]), np.array([-10.0, -10.0, -10.0]))
    result = analyze_supports(points, directions, wrench)
    assert result.equilibrium and result.reactions_positive
    assert np.all(result.reactions > 0.0)
    np.testing.assert_allclose(result.matrix.T @ result.reactions + wrench, 0.0, atol=1e-12)
    assert result.residual < 1e-12
    # The stop takes the whole force component toward it.
    assert result.reactions[5] == pytest.approx(10.0)


def test_321_force_without_x_component_loads_guide_and_stop() -> None:
    # The paper: under the force along direction 7, p1, p2, p3 and p6 are positive.
    points, directions = scheme_321(0.02, 0.01, 0.03)
    wrench = wrench_at(np.array([-0.008, 0.03, 0.0]), np.array([0.0, -5.0, -8.0]))
    result = analyze_supports(points, directions, wrench)
    assert result.equilibrium
    assert np.all(result.reactions[[0, 1, 2, 5]] > 0.0)
    assert not result.reactions_positive  # the walls would have to pull (p4 < 0)


def test_stage1_has_no_equilibrium_with_force_toward_the_stop() -> None:
    points, directions = scheme_321(0.02, 0.01, 0.03)
    wrench = wrench_at(np.array([-0.008, 0.03, 0.005]), np.array([-10.0, -10.0, -10.0]))
    result = analyze_supports(points[:5], directions[:5], wrench)
    assert not result.equilibrium and not result.reactions_positive
    assert result.residual == pytest.approx(10.0)  # the unbalanced force along Y


def test_pulling_wrench_gives_negative_reactions() -> None:
    points, directions = scheme_321(0.02, 0.01, 0.03)
    wrench = -wrench_at(np.array([-0.008, 0.03, 0.005]), np.array([-10.0, -10.0, -10.0]))
    result = analyze_supports(points, directions, wrench)
    assert result.equilibrium and not result.reactions_positive
    assert np.all(result.reactions < 0.0)


def random_supports(rng: np.random.Generator, count: int) -> tuple[np.ndarray, np.ndarray]:
    """Return random support points (within 5 cm) and unit directions."""
    points = rng.uniform(-0.05, 0.05, size=(count, 3))
    directions = rng.normal(size=(count, 3))
    return points, directions / np.linalg.norm(directions, axis=1, keepdims=True)


def degenerate_sets(rng: np.random.Generator) -> list[tuple[np.ndarray, np.ndarray, int]]:
    """Return (points, directions, expected rank) for generic and degenerate support sets."""
    sets = []
    for count in (2, 4, 5, 6, 8):
        points, directions = random_supports(rng, count)
        sets.append((points, directions, min(count, 6)))
    points, _ = random_supports(rng, 7)
    sets.append((points, np.tile([0.0, 0.0, 1.0], (7, 1)), 3))  # all normals parallel
    centre = np.array([0.01, -0.02, 0.03])
    _, directions = random_supports(rng, 7)
    lengths = rng.uniform(-0.04, 0.04, size=(7, 1))
    sets.append((centre + lengths * directions, directions, 3))  # all lines through one point
    points, directions = scheme_321(0.02, 0.01, 0.03)
    sets.append((points[:5], directions[:5], 5))
    return sets


def test_free_motions_are_an_orthonormal_null_space() -> None:
    rng = np.random.default_rng(1)
    for points, directions, rank in degenerate_sets(rng):
        result = analyze_supports(points, directions)
        assert result.rank == rank
        assert result.free_motions.shape == (6 - rank, 6)
        np.testing.assert_allclose(result.matrix @ result.free_motions.T, 0.0, atol=1e-12)
        np.testing.assert_allclose(result.free_motions @ result.free_motions.T,
                                   np.eye(6 - rank), atol=1e-12)


def test_rank_and_free_motions_are_invariant_under_rigid_transformation() -> None:
    rng = np.random.default_rng(2)
    for points, directions, rank in degenerate_sets(rng):
        rotation = random_rotation(rng)
        shift = rng.uniform(-0.03, 0.03, size=3)
        before = analyze_supports(points, directions)
        after = analyze_supports(points @ rotation.T + shift, directions @ rotation.T)
        assert after.rank == before.rank == rank
        # A twist (v, w) of the part seen from the moved frame is (R v + t x R w, R w).
        v = before.free_motions[:, :3] @ rotation.T
        w = before.free_motions[:, 3:] @ rotation.T
        moved = np.hstack((v + np.cross(shift, w), w))
        np.testing.assert_allclose(projector(moved), projector(after.free_motions), atol=1e-9)


def test_degenerate_sets() -> None:
    rng = np.random.default_rng(3)
    points, _ = random_supports(rng, 9)
    parallel = analyze_supports(points, np.tile([0.0, 1.0, 0.0], (9, 1)))
    assert parallel.rank == 3
    # Parallel normals leave the two translations across them and the rotation about them.
    np.testing.assert_allclose(projector(parallel.free_motions),
                               projector(np.eye(6)[[0, 2, 4]]), atol=1e-9)
    _, directions = random_supports(rng, 9)
    concurrent = analyze_supports(np.zeros((9, 3)) + directions * 0.02, directions)
    assert concurrent.rank == 3  # lines through the origin: rotations about it stay free
    np.testing.assert_allclose(projector(concurrent.free_motions),
                               projector(np.eye(6)[3:]), atol=1e-9)


def test_duplicated_supports_add_no_rank_and_share_the_load() -> None:
    points, directions = scheme_321(0.02, 0.01, 0.03)
    wrench = wrench_at(np.array([-0.008, 0.03, 0.005]), np.array([-10.0, -10.0, -10.0]))
    single = analyze_supports(points, directions, wrench)
    double = analyze_supports(np.vstack((points, points)), np.vstack((directions, directions)),
                              wrench)
    assert double.rank == 6 and double.determinant == 0.0
    assert double.reactions_positive
    np.testing.assert_allclose(double.reactions[:6] + double.reactions[6:], single.reactions,
                               atol=1e-9)
    stage1 = analyze_supports(np.vstack((points[:5], points[:2])),
                              np.vstack((directions[:5], directions[:2])))
    assert stage1.rank == 5


def contact_patch(rng: np.random.Generator, noise: float) -> tuple[np.ndarray, np.ndarray]:
    """Return Stage 1 contacts as a simulation reports them: 4 on the guide, 4 on the wall."""
    guide = np.array([[-0.02, 0.01, 0.0], [0.02, 0.01, 0.0], [0.02, 0.05, 0.0],
                      [-0.02, 0.05, 0.0]])
    wall = np.array([[-0.02, 0.01, 0.002], [-0.02, 0.01, 0.008], [-0.02, 0.05, 0.002],
                     [-0.02, 0.05, 0.008]])
    points = np.vstack((guide, wall)) + rng.normal(scale=noise, size=(8, 3))
    directions = np.vstack((np.tile([0.0, 0.0, 1.0], (4, 1)), np.tile([1.0, 0.0, 0.0], (4, 1))))
    return points, directions + rng.normal(scale=noise, size=(8, 3))


def test_noisy_contacts_keep_the_free_motion_with_the_default_tolerance() -> None:
    rng = np.random.default_rng(4)
    exact = analyze_supports(*contact_patch(rng, 0.0))
    assert exact.rank == 5
    np.testing.assert_allclose(exact.free_motions, [[0, 1, 0, 0, 0, 0]], atol=1e-12)
    for _ in range(20):
        points, directions = contact_patch(rng, 3e-4)  # 0.3 mm and 0.3 mrad of noise
        noisy = analyze_supports(points, directions)
        assert noisy.rank == 5
        assert abs(noisy.free_motions[0, 1]) > 0.999  # still the slide along Y
        assert analyze_supports(points, directions, rtol=1e-9).rank == 6
        with_stop = analyze_supports(np.vstack((points, np.zeros(3))),
                                     np.vstack((directions, [0.0, 1.0, 0.0])))
        assert with_stop.rank == 6
    assert DEFAULT_RTOL == 1e-3


def test_closely_spaced_supports_need_a_finer_tolerance() -> None:
    # Guide supports 2 mm apart, 4 cm from the origin: weakly located, below the default.
    matrix = matrix_321(0.01, 0.04, 0.002)
    assert analyze_matrix(matrix).rank < 6
    assert analyze_matrix(matrix, rtol=1e-6).rank == 6


def test_no_supports() -> None:
    result = analyze_supports(np.zeros((0, 3)), [], wrench=[0, 0, -1, 0, 0, 0])
    assert result.rank == 0 and result.dof == 6
    np.testing.assert_allclose(result.free_motions, np.eye(6))
    assert result.determinant == 0.0 and result.condition_number == float('inf')
    assert not result.equilibrium and not result.reactions_positive
    assert result.reactions.shape == (0,)


def test_small_motion_round_trip() -> None:
    rng = np.random.default_rng(5)
    points, directions = scheme_321(0.02, 0.01, 0.03)
    result = analyze_supports(points, directions)
    motion = rng.normal(scale=1e-3, size=6)
    np.testing.assert_allclose(small_motion(result, result.matrix @ motion), motion, atol=1e-12)
    with pytest.raises(ValueError, match='not determined'):
        small_motion(analyze_supports(points[:5], directions[:5]), np.zeros(5))
    with pytest.raises(ValueError, match='shape'):
        small_motion(result, np.zeros(5))


def test_batched_matches_single() -> None:
    rng = np.random.default_rng(6)
    stack = []
    for index in range(60):
        points, directions = random_supports(rng, 6)
        if index % 3 == 1:
            directions[:, :] = directions[0]  # rank 3
        elif index % 3 == 2:
            points, directions = scheme_321(*rng.uniform(0.005, 0.05, 3))
            directions[5] = directions[4]  # stop replaced by a second wall support: rank 5
        stack.append(plucker_rows(points, directions))
    stack = np.array(stack)
    batch = analyze_matrices(stack)
    for index, matrix in enumerate(stack):
        single = analyze_matrix(matrix)
        assert batch.ranks[index] == single.rank
        assert batch.dofs[index] == single.dof
        assert batch.determinants[index] == pytest.approx(single.determinant, abs=1e-15)
        assert batch.condition_numbers[index] == pytest.approx(single.condition_number, rel=1e-6)
    assert set(batch.ranks.tolist()) == {3, 5, 6}
    short = analyze_matrices(stack[::3, :4])
    assert np.all(short.ranks == 4) and np.all(short.determinants == 0.0)
    assert np.all(np.isinf(short.condition_numbers))


def test_batched_plucker_rows() -> None:
    rng = np.random.default_rng(7)
    for count in (2, 30):  # a small and a large stack take different cross-product paths
        points = rng.normal(size=(count, 6, 3))
        directions = rng.normal(size=(count, 6, 3))
        rows = plucker_rows(points, directions)
        assert rows.shape == (count, 6, 6)
        unit = directions / np.linalg.norm(directions, axis=2, keepdims=True)
        np.testing.assert_allclose(rows[..., 3:], np.cross(points, unit), atol=1e-15)
        for index in range(count):
            np.testing.assert_allclose(rows[index],
                                       plucker_rows(points[index], directions[index]))


@pytest.mark.parametrize('points, directions, message', [
    ([[0, 0, 0], [1, 0, 0]], [[0, 0, 1], [0, 0, 0]], r'directions\[1\] is zero'),
    ([[0, 0, 0], [1, np.nan, 0]], [[0, 0, 1], [0, 0, 1]], r'points\[1\] is not finite'),
    ([[0, 0, 0]], [[0, np.inf, 1]], r'directions\[0\] is not finite'),
    ([[0, 0]], [[0, 1]], r'points must have shape \(N, 3\)'),
    ([[0, 0, 0], [1, 1, 1]], [[0, 0, 1]], 'same shape'),
    ([['x', 0, 0]], [[0, 0, 1]], 'points must be an array of numbers'),
    ([[0, 0, 0], [0, 0, 0]], [[0, 0, 1], [1e300, 1e300, 0]],
     r'directions\[1\] is too long to normalise'),
    ([[0, 0, 0]], [[1e-300, 0, 0]], r'directions\[0\] is zero'),
    ([[1.5e308, -1.5e308, 0]], [[0.6, 0.8, 0]], r'points\[0\] is too far out'),
    # The first bad item in the order above: the points, then the directions.
    ([[0, 0, 0], [np.inf, 0, 0]], [[0, 0, 0], [0, 0, 1]], r'points\[1\] is not finite'),
    ([[0, 0, np.nan]], [[np.nan, 0, 1]], r'points\[0\] is not finite'),
    ([[0, 0, 0], [0, 0, 0]], [[0, 0, 0], [0, np.nan, 1]], r'directions\[1\] is not finite'),
])
def test_bad_supports_are_named(points: list, directions: list, message: str) -> None:
    with pytest.raises(ValueError, match=message):
        analyze_supports(points, directions)


@pytest.mark.parametrize('kwargs, message', [
    ({'wrench': [1, 2, 3]}, 'wrench must be 6 numbers'),
    ({'wrench': [1, 2, 3, 4, 5, np.nan]}, 'wrench is not finite'),
    ({'rtol': 0.0}, 'rtol'),
    ({'rtol': 2.0}, 'rtol'),
])
def test_bad_options_are_named(kwargs: dict, message: str) -> None:
    points, directions = scheme_321(0.02, 0.01, 0.03)
    with pytest.raises(ValueError, match=message):
        analyze_supports(points, directions, **kwargs)


def test_bad_matrices_are_named() -> None:
    with pytest.raises(ValueError, match=r'support matrix must have shape \(N, 6\)'):
        analyze_matrix(np.zeros((3, 5)))
    with pytest.raises(ValueError, match=r'support matrix\[2\] is not finite'):
        analyze_matrix(np.vstack((np.eye(6)[:2], [[np.nan] * 6])))
    with pytest.raises(ValueError, match=r'\(B, N, 6\)'):
        analyze_matrices(np.zeros((6, 6)))
    with pytest.raises(ValueError, match=r'matrices\[1\]\[0\] is not finite'):
        analyze_matrices(np.stack((np.eye(6), np.full((6, 6), np.inf))))


def test_many_supports_take_memory_in_proportion_to_their_number() -> None:
    tracemalloc = pytest.importorskip('tracemalloc')
    count = 5000
    generator = np.random.default_rng(9)
    points, directions = generator.normal(size=(count, 3)), generator.normal(size=(count, 3))
    tracemalloc.start()
    try:
        analysis = analyze_supports(points, directions, wrench=[0, 0, -1, 0, 0, 0])
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert analysis.rank == 6 and analysis.reactions.shape == (count,)
    assert analysis.equilibrium
    # The rows and a reduced U are 2 x 5000 x 6 doubles (0.5 MB); a full U alone is 200 MB.
    assert peak < 10e6
