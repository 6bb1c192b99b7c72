"""Parts: the paper's presets, custom cylinders and prisms, validation."""

import math

from adaptive_gripper.parts import (make_part, MAX_SECTION_VERTICES, PLASTIC_DENSITY,
                                    polygon_area, preset, PRESETS, section_inertia)
import numpy as np
import pytest


@pytest.mark.parametrize('name, width, height', [('T1', 0.050, 0.044), ('T2', 0.050, 0.025),
                                                 ('C', 0.050, 0.050), ('P', None, 0.047)])
def test_presets_keep_the_papers_sizes(name: str, width: 'float | None', height: float) -> None:
    part = preset(name)
    assert part.height == pytest.approx(height)
    if width is not None:
        assert part.width == pytest.approx(width)
    assert part.mass() == pytest.approx(PLASTIC_DENSITY * part.area * part.length)


def test_pentagon_is_regular() -> None:
    section = preset('P').section
    sides = np.linalg.norm(np.roll(section, -1, axis=0) - section, axis=1)
    np.testing.assert_allclose(sides, sides[0], rtol=1e-12)


def test_cylinder_polygon_has_the_radius_inscribed() -> None:
    polygon = preset('C').polygon(12)
    centre = polygon.mean(axis=0)
    # Every side is tangent to the circle of radius R about the centre.
    edges = np.roll(polygon, -1, axis=0) - polygon
    normals = np.column_stack([edges[:, 1], -edges[:, 0]])
    normals /= np.linalg.norm(normals, axis=1)[:, None]
    offsets = np.abs(np.sum((polygon - centre) * normals, axis=1))
    np.testing.assert_allclose(offsets, 0.025, rtol=1e-12)
    assert polygon[:, 1].min() == 0.0


def test_overrides_and_shape_codes() -> None:
    small = make_part('C', radius=0.01, length=0.03)
    assert (small.radius, small.length, small.preset) == (0.01, 0.03, 'C')
    custom = make_part('', 2, section=[[0, 0], [0, 0.02], [0.03, 0.0]])  # clockwise given
    assert custom.shape == 'prism'
    assert polygon_area(custom.section) == pytest.approx(0.5 * 0.02 * 0.03)
    assert make_part(shape=1, radius=0.02).shape == 'cylinder'
    assert set(PRESETS) == {'T1', 'T2', 'C', 'P'}


def test_section_inertia_of_a_rectangle() -> None:
    b, h = 0.04, 0.01
    i_uu, i_vv, i_uv = section_inertia(np.array([[0, 0], [b, 0], [b, h], [0, h]]))
    assert i_uu == pytest.approx(b * h ** 3 / 12)
    assert i_vv == pytest.approx(h * b ** 3 / 12)
    assert i_uv == pytest.approx(0.0, abs=1e-18)


_SQUARE = [[0.0, 0.0], [0.02, 0.0], [0.02, 0.02], [0.0, 0.02]]
_PENTAGRAM = [[0.02 * math.cos(math.pi / 2 + 4 * math.pi * k / 5),
               0.02 * math.sin(math.pi / 2 + 4 * math.pi * k / 5)] for k in range(5)]


@pytest.mark.parametrize('kwargs, match', [
    ({'preset': 'T3'}, 'unknown part preset'),
    ({}, 'needs a shape'),
    ({'shape': 'cone'}, 'shape'),
    ({'shape': 7}, 'shape code'),
    ({'shape': 'cylinder'}, 'positive radius'),
    ({'shape': 'cylinder', 'radius': -0.01}, 'radius'),
    ({'shape': 'cylinder', 'radius': math.inf}, 'radius'),
    ({'preset': 'C', 'section': [[0, 0], [1, 0], [0, 1]]}, 'prisms only'),
    ({'preset': 'T1', 'radius': 0.01}, 'cylinders only'),
    ({'preset': 'T1', 'shape': 'cylinder'}, 'contradicts'),
    ({'shape': 'prism'}, 'at least 3'),
    ({'shape': 'prism', 'section': [[0, 0], [0.01, 0]]}, 'at least 3'),
    ({'shape': 'prism', 'section': [[0, 0], [0.01, 0], [0.02, 0]]}, 'no area'),
    ({'shape': 'prism', 'section': [[0, 0], [0.04, 0], [0.01, 0.01], [0.04, 0.04],
                                    [0, 0.04]]}, 'not convex'),
    ({'shape': 'prism', 'section': [[0, 0], [0.01, 0], [float('nan'), 0.01]]}, 'non-finite'),
    ({'preset': 'C', 'length': 2.0}, 'length'),
    ({'shape': 'cylinder', 'radius': 1e-300, 'length': 0.04}, 'radius = 1e-300 m is outside'),
    ({'shape': 'cylinder', 'radius': 0.0009}, 'radius'),
    ({'preset': 'C', 'length': 1e-4}, 'length = 0.0001 m is outside'),
    ({'shape': 'prism', 'section': [[0, 0], [0.02, 0], [0.02, 0.0005], [0, 0.0005]]},
     'section is 0.5 mm high, less than 1 mm'),
    ({'shape': 'prism', 'section': [[0, 0], [1e-300, 0], [0, 1e-300]]}, 'no area'),
    ({'shape': 'prism', 'section': _PENTAGRAM}, 'not simple: its outline winds 2 times'),
    ({'shape': 'prism', 'section': _SQUARE * 2}, 'not simple: its outline winds 2 times'),
    ({'shape': 'prism', 'section': _SQUARE + _SQUARE[:1]}, 'vertices 0 and 4 coincide'),
    ({'shape': 'prism', 'section': [[0, 0], [0.02, 0], [0.02, 0], [0, 0.02]]},
     'vertices 1 and 2 coincide'),
    ({'shape': 'prism', 'section': [[0, 0], [0.02, 0], [0.02, 0.02], [0.01, -0.01],
                                    [0, 0.02]]}, 'section is not'),
    ({'shape': 'prism', 'section': [[0, 0]] * 10001}, 'more than 10000'),
])
def test_bad_parts_are_refused_with_the_reason(kwargs: dict, match: str) -> None:
    with pytest.raises(ValueError, match=match):
        make_part(**kwargs)


def test_a_part_of_1e_300_m_is_refused_from_its_message() -> None:
    messages = pytest.importorskip('adaptive_gripper_interfaces.msg')
    from adaptive_gripper.ros.conversions import part_from_msg
    message = messages.Part(preset='', shape=messages.Part.SHAPE_CYLINDER, radius=1e-300,
                            length=0.04)
    with pytest.raises(ValueError, match='radius'):
        part_from_msg(message)


@pytest.mark.parametrize('count', [100, 1000])
def test_a_round_prism_is_simplified_to_a_bounded_inscribed_polygon(count: int) -> None:
    radius = 0.02
    angles = 2 * math.pi * np.arange(count) / count
    circle = radius * np.column_stack([np.cos(angles), np.sin(angles)])
    part = make_part(shape='prism', section=circle)
    kept = part.section
    assert 3 <= len(kept) <= MAX_SECTION_VERTICES
    # Every kept vertex is one of the given ones, shifted alike onto the guide, in their order.
    shifts = circle - kept[0]
    second = np.linalg.norm(kept[1] + shifts[:, None, :] - circle[None], axis=2).min(axis=1)
    given = circle - shifts[int(np.argmin(second))]
    indices = [int(np.argmin(np.linalg.norm(given - vertex, axis=1))) for vertex in kept]
    np.testing.assert_allclose(given[indices], kept, atol=1e-12)
    start = indices.index(min(indices))
    assert indices[start:] + indices[:start] == sorted(indices)
    assert polygon_area(kept) == pytest.approx(math.pi * radius ** 2, rel=0.01)
    assert polygon_area(kept) < polygon_area(circle)
    assert part.width == pytest.approx(2 * radius, rel=0.01)


def test_collinear_vertices_are_dropped_and_nothing_else() -> None:
    edge = [[0.02 * k / 10, 0.0] for k in range(10)]
    part = make_part(shape='prism', section=edge + [[0.02, 0.0], [0.02, 0.02], [0.0, 0.02]])
    np.testing.assert_allclose(part.section, _SQUARE)
    pentagon = make_part(shape='prism', section=preset('P').section)
    np.testing.assert_array_equal(pentagon.section, preset('P').section)


def test_a_bad_vertex_is_named_in_the_given_order() -> None:
    clockwise = [[0.0, 0.02], [0.04, 0.02], [0.02, 0.01], [0.04, 0.0], [0.0, 0.0]]
    with pytest.raises(ValueError, match='vertex 2 turns the wrong way'):
        make_part(shape='prism', section=clockwise)
