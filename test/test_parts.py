"""Parts: the paper's presets, custom cylinders and prisms, validation."""

import math

from adaptive_gripper.parts import (make_part, PLASTIC_DENSITY, polygon_area, preset, PRESETS,
                                    section_inertia)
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
])
def test_bad_parts_are_refused_with_the_reason(kwargs: dict, match: str) -> None:
    with pytest.raises(ValueError, match=match):
        make_part(**kwargs)
