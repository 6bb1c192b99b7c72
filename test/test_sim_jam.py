"""
The rigid jaw's jam in simulation: a part wedged within its friction cone stays where it is.

Link 7 (face friction 0.2) meets a cylinder on the guide (friction 0.2) at a face angle between
the paper's bound arctan(k_f f2) = 14.6 deg and the Coulomb wedge's 2 arctan(0.2) = 22.6 deg: the
part is a two-force body inside both friction cones, so however hard the motor pushes it must not
move (the solver's creep would show as a drift toward S). Above 22.6 deg the same push slides it
to the stop.
"""

import math

from adaptive_gripper.hardware.interface import DriveCommand
from adaptive_gripper.parts import make_part
from adaptive_gripper.sim.backend import create_simulation
from adaptive_gripper.theory.jaw_equations import alpha_cur
import pytest

#: Largest creep of a wedged part, m/s.
CREEP = 1e-4


@pytest.fixture(scope='module')
def rigid():
    sim = create_simulation('rigid')
    yield sim
    sim.close()


def _push(sim, radius: float, gap: float, seconds: float) -> list[tuple[float, float, bool]]:
    """Drive link 7 at 12 V, 2 A against a cylinder; return (time, gap, touching) per 10 ms."""
    sim.spawn_part(make_part('C', radius=radius, length=0.038), gap)
    sim.write(DriveCommand(voltage=12.0, current_limit=2.0))
    trace = []
    for _ in range(int(seconds / 0.01)):
        state = sim.read(sim.state.stamp + 0.01, 0.01)
        touching = 'active_link' in state.contacts['body']
        trace.append((state.stamp, sim.probe.gap(), touching))
    return trace


def test_a_wedged_cylinder_does_not_creep(rigid) -> None:
    radius, gap = 0.012, 0.05
    alpha = math.degrees(float(alpha_cur(gap, radius, rigid.model.extra['params'])))
    assert 14.6 < alpha < 22.6
    trace = _push(rigid, radius, gap, 1.6)
    first = next(index for index, (_, _, touching) in enumerate(trace) if touching)
    # After 0.3 s to build the clamping force, 0.8 s more of full push: no drift.
    settled = [entry for entry in trace[first + 30:] if entry[2]]
    assert len(settled) >= 70
    (start, gap_start, _), (end, gap_end, _) = settled[0], settled[-1]
    assert abs(gap_end - gap_start) / (end - start) < CREEP
    assert gap_end > gap - 1e-3


def test_above_the_coulomb_bound_the_cylinder_slides_to_the_stop(rigid) -> None:
    radius, gap = 0.010, 0.03
    alpha = math.degrees(float(alpha_cur(gap, radius, rigid.model.extra['params'])))
    assert alpha > 22.6
    trace = _push(rigid, radius, gap, 1.5)
    assert trace[-1][1] < 1e-3
