"""The contact observer: supports from contacts, merging, rank and free motions, reactions."""

import math

from adaptive_gripper.hardware.contacts import merge_contacts
from adaptive_gripper.hardware.interface import Contact
from adaptive_gripper.locating.locator import contact_gap, guide_base
from adaptive_gripper.locating.observer import ContactObserver, ObserverConfig
from adaptive_gripper.parts import preset
import numpy as np
import pytest


def contact(body: str, point, normal, force: float = 1.0) -> Contact:
    return Contact(body, np.array(point, dtype=float), np.array(normal, dtype=float), force)


# The 3-2-1 scheme in the gripper frame: a 40 x 30 mm block face on the guide, its end face on
# the wall (y = 0), its front face on the stop S (x = 0) once located.
GUIDE_POINTS = ([0.01, 0.005, 0], [0.04, 0.005, 0], [0.025, 0.03, 0])
GUIDE = [contact('guide', p, [0, 0, 1]) for p in GUIDE_POINTS]
WALL = [contact('wall', p, [0, 1, 0]) for p in ([0.01, 0, 0.01], [0.04, 0, 0.01])]
STOP = [contact('stop', [0, 0.02, 0.01], [1, 0, 0])]
CLAMP = [contact('contact_link', [0.03, 0.02, 0.02], [-0.3, -0.2, -0.93], 5.0)]


def test_guide_and_wall_leave_the_slide_along_the_guide() -> None:
    observation = ContactObserver().observe(0.0, GUIDE + WALL + CLAMP)
    assert (observation.rank, observation.dof) == (5, 1)
    np.testing.assert_allclose(np.abs(observation.free_motions[0]), [1, 0, 0, 0, 0, 0],
                               atol=1e-9)
    assert not observation.located and not observation.on_stop
    assert observation.clamp_touching
    assert observation.distance_to_stop == pytest.approx(0.01)


def test_the_stop_locates_and_the_clamp_makes_all_reactions_positive() -> None:
    weight = np.array([0, -0.1, -0.3, 0, 0, 0], dtype=float)
    observation = ContactObserver().observe(0.0, GUIDE + WALL + STOP + CLAMP,
                                            external_wrench=weight)
    assert observation.rank == 6 and observation.located and observation.on_stop
    assert observation.distance_to_stop == 0.0
    assert observation.reactions is not None and len(observation.reactions) == 6
    assert observation.reactions_positive


def test_a_clamp_pulling_the_part_off_a_support_is_not_clamped() -> None:
    pull = [contact('contact_link', [0.03, 0.02, 0.02], [0.0, 0.0, 1.0], 5.0)]
    observation = ContactObserver().observe(0.0, GUIDE + WALL + STOP + pull)
    assert observation.rank == 6 and not observation.reactions_positive


def test_near_duplicates_merge_into_one_support() -> None:
    base = GUIDE[0]
    copies = [contact('guide', base.position + [1e-4 * k, 0, 0], [0, 0, 1], 0.5)
              for k in range(4)]
    merged = merge_contacts(copies + [GUIDE[1]], distance=0.001)
    assert len(merged) == 2
    assert merged[0]['normal_force'] == pytest.approx(2.0)
    np.testing.assert_allclose(merged[0]['position'], base.position + [1.5e-4, 0, 0])
    # Same place, other surface: not merged.
    assert len(merge_contacts([GUIDE[0], contact('wall', GUIDE[0].position, [0, 1, 0])])) == 2
    observation = ContactObserver(ObserverConfig(cluster_distance=0.001)).observe(
        0.0, copies + GUIDE[1:] + WALL)
    assert observation.contact_count == 5 and observation.rank == 5


def test_a_cylinder_turning_about_its_axis_still_counts_as_located() -> None:
    # Line contacts through the axis (x = 0.02, z = 0.02): guide, stop, and the end face.
    axis_point, axis = np.array([0.02, 0.0, 0.02]), np.array([0.0, 1.0, 0.0])
    supports = ([contact('guide', [0.02, y, 0], [0, 0, 1]) for y in (0.005, 0.035)]
                + [contact('stop', [0.0, y, 0.02], [1, 0, 0]) for y in (0.005, 0.035)]
                + [contact('wall', p, [0, 1, 0]) for p in ([0.01, 0, 0.02], [0.03, 0, 0.02],
                                                           [0.02, 0, 0.035])])
    observer = ContactObserver()
    plain = observer.observe(0.0, supports)
    assert plain.rank == 5 and not plain.located
    symmetric = observer.observe(0.0, supports, symmetry=(axis_point, axis))
    assert symmetric.symmetric_free and symmetric.located and symmetric.rank == 5


@pytest.mark.parametrize('kwargs', [{'cluster_distance': 0.0}, {'cluster_angle': 4.0},
                                    {'rtol': 1.0}, {'min_force': -1.0}])
def test_bad_observer_configuration_is_refused(kwargs: dict) -> None:
    with pytest.raises(ValueError):
        ObserverConfig(**kwargs)


def _guide(*xs: float) -> list:
    return [Contact('guide', np.array([x, 0.01, 0.0]), np.array([0.0, 0.0, 1.0]), 1.0)
            for x in xs]


def test_the_gap_comes_from_the_near_end_of_the_face_on_the_guide() -> None:
    t2 = preset('T2')
    base = guide_base(t2)
    assert base == pytest.approx(float(np.ptp(t2.section[:, 0])))
    assert guide_base(preset('C')) == 0.0
    # the whole face on the guide: its near end
    assert contact_gap(_guide(0.027, 0.077), base=base, previous=0.028) == pytest.approx(0.027)
    # the near end lifted for an instant: the far end alone, 50 mm further, is not the gap
    assert contact_gap(_guide(0.0770, 0.0774), base=base,
                       previous=0.0281) == pytest.approx(0.0274)
    # ... nor when it is further than GAP_JUMP from the previous estimate: unknown, no jump
    assert math.isnan(contact_gap(_guide(0.0770, 0.0774), base=base, previous=0.020))
    # without a previous estimate one end alone is unknown; without the shape, the near end
    assert math.isnan(contact_gap(_guide(0.0770, 0.0774), base=base))
    assert contact_gap(_guide(0.0770, 0.0774)) == pytest.approx(0.077)
    # on the stop the gap is 0, with no contact on the guide it is unknown
    assert contact_gap([Contact('stop', np.zeros(3), np.array([1.0, 0.0, 0.0]), 1.0)]) == 0.0
    assert math.isnan(contact_gap([]))
