"""A sample's contacts as one array: conversion, merging, clamping wrench."""

import math

from adaptive_gripper.hardware.contacts import cluster_contacts, merge_contacts, on_surfaces
from adaptive_gripper.hardware.interface import BODY_LENGTH, Contact, contact_array, CONTACT_DTYPE
from adaptive_gripper.locating.observer import clamp_wrench
import numpy as np
import pytest

BODIES = ['guide', 'wall', 'stop', 'contact_link']
#: Merged values are sums in another order than member by member: they agree to rounding, a
#: few ulp of sums of at most 40 terms (about 1e-14 relative); 1e-12 leaves a margin and still
#: catches any wrong weight or member.
RTOL, ATOL = 1e-12, 1e-15


def random_contacts(rng: np.random.Generator, count: int) -> list[Contact]:
    """Return ``count`` contacts a few mm apart on random surfaces, some without load."""
    contacts = []
    for _ in range(count):
        normal = np.array([0.0, 0.0, 1.0]) + 0.3 * rng.standard_normal(3)
        force = float(rng.choice([0.0, rng.uniform(0.1, 3.0)]))
        contacts.append(Contact(str(rng.choice(BODIES)), rng.uniform(0, 0.008, 3),
                                normal / np.linalg.norm(normal), force,
                                rng.uniform(-0.5, 0.5, 3)))
    return contacts


def test_contacts_become_one_array_exactly() -> None:
    contacts = random_contacts(np.random.default_rng(0), 20)
    array = contact_array(contacts)
    assert array.dtype == CONTACT_DTYPE and array.shape == (20,)
    for contact, element in zip(contacts, array):
        assert element['body'] == contact.body
        assert element['normal_force'] == contact.normal_force
        for name in ('position', 'normal', 'friction'):
            assert element[name].tolist() == getattr(contact, name).tolist()
    assert contact_array(array) is array
    assert contact_array(None).shape == (0,) and contact_array([]).dtype == CONTACT_DTYPE
    assert on_surfaces(array, ('stop',)).tolist() == [c.body == 'stop' for c in contacts]


def test_a_surface_name_too_long_is_refused() -> None:
    name = 'x' * (BODY_LENGTH + 1)
    with pytest.raises(ValueError, match='longer than'):
        contact_array([Contact(name, np.zeros(3), np.array([0.0, 0.0, 1.0]), 1.0)])


def greedy_reference(contacts: list[Contact], distance: float, angle: float) -> list:
    """Return the clusters as documented, member by member: [(seed, [member indices])]."""
    taken = [False] * len(contacts)
    clusters = []
    for seed, first in enumerate(contacts):
        if taken[seed]:
            continue
        members = [k for k in range(seed, len(contacts)) if not taken[k]
                   and contacts[k].body == first.body
                   and float(np.sum((contacts[k].position - first.position) ** 2)) < distance ** 2
                   and float(contacts[k].normal @ first.normal) > math.cos(angle)]
        for k in members:
            taken[k] = True
        clusters.append((seed, members))
    return clusters


@pytest.mark.parametrize('seed', range(4))
def test_merging_follows_the_greedy_rule_to_rounding(seed: int) -> None:
    contacts = random_contacts(np.random.default_rng(seed), 40)
    merged, seeds = cluster_contacts(contacts, 0.003, 0.35)
    reference = greedy_reference(contacts, 0.003, 0.35)
    assert seeds.tolist() == [first for first, _ in reference]
    assert len(merged) < len(contacts)
    for element, (first, members) in zip(merged, reference):
        group = [contacts[k] for k in members]
        forces = np.array([c.normal_force for c in group])
        weights = forces if forces.sum() > 0 else np.ones(len(group))
        direction = weights @ np.array([c.normal for c in group])
        assert element['body'] == contacts[first].body
        np.testing.assert_allclose(element['normal_force'], forces.sum(), RTOL, ATOL)
        np.testing.assert_allclose(
            element['position'], weights @ np.array([c.position for c in group]) / weights.sum(),
            RTOL, ATOL)
        np.testing.assert_allclose(element['normal'], direction / np.linalg.norm(direction),
                                   RTOL, ATOL)
        np.testing.assert_allclose(element['friction'],
                                   np.sum([c.friction for c in group], axis=0), RTOL, ATOL)


def test_contacts_with_nothing_to_merge_come_back_as_they_are() -> None:
    array = contact_array([Contact(body, np.array([0.01 * k, 0.0, 0.0]),
                                   np.array([0.0, 0.0, 1.0]), 1.0)
                           for k, body in enumerate(BODIES)])
    merged, seeds = cluster_contacts(array, 0.003, 0.35)
    assert merged is array and seeds.tolist() == [0, 1, 2, 3]
    assert len(merge_contacts(array[:1])) == 1 and len(merge_contacts([])) == 0


@pytest.mark.parametrize('axis', [0, 1, 2])
def test_pairs_near_the_merge_distance_merge_only_inside_it(axis: int) -> None:
    # A hair inside and outside the radius along each axis and a diagonal: the squared distance
    # is taken from the Gram matrix, exact to about 1e-16 of the points' squared norms, far
    # finer than these margins of 1e-9 of the radius.
    distance = 0.003
    for scale, close in ((1 - 1e-9, True), (1 - 1e-6, True), (1 + 1e-9, False), (1.5, False)):
        for direction in (np.eye(3)[axis], np.array([1.0, 1.0, 0.0]) / math.sqrt(2)):
            start = np.array([0.01, 0.02, 0.0])
            pair = [Contact('guide', point, np.array([0.0, 0.0, 1.0]), 1.0)
                    for point in (start, start + distance * scale * direction)]
            assert len(merge_contacts(pair, distance, 0.35)) == (1 if close else 2)


def test_the_clamping_wrench_is_the_sum_of_forces_and_moments() -> None:
    rng = np.random.default_rng(7)
    for count in range(6):
        contacts = random_contacts(rng, count)
        forces = np.array([c.normal_force * c.normal + c.friction for c in contacts])
        positions = np.array([c.position for c in contacts])
        expected = np.zeros(6)
        if count:
            expected = np.concatenate([forces.sum(axis=0),
                                       np.cross(positions, forces).sum(axis=0)])
        np.testing.assert_allclose(clamp_wrench(contact_array(contacts)), expected, RTOL, ATOL)
