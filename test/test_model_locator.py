"""
The sensorless (model) locating source: recorded motor traces, geometry, bad goals, selection.

The traces in test/data/motor_*.json are what the simulated drive reported each control period
of one grasp (time, motor angle, current, limiting, joint B locked), with the contact source's
stages of the same grasp as the reference (recorded by
:func:`adaptive_gripper.experiments.sensorless.record_trace`). The model reads only the samples
and the goal's part.
"""

from dataclasses import replace
import json
import math
from pathlib import Path

from adaptive_gripper.control.grasp import ERROR_INVALID_GOAL
from adaptive_gripper.control.jobs import GraspGoal
from adaptive_gripper.control.loop import DriverLoop
from adaptive_gripper.experiments.run import run_grasp
from adaptive_gripper.experiments.sensorless import support_truth
from adaptive_gripper.files import config_path
from adaptive_gripper.hardware.interface import (Capabilities, DriveCommand, GripperHardware,
                                                 HardwareState, MotorReading, SimulationControls)
from adaptive_gripper.locating.linkage import check_part, LinkageGeometry, part_outline
from adaptive_gripper.locating.model import ModelLocator, PIVOT_HEIGHT, pivot_height
from adaptive_gripper.locating.model_tuning import ModelConfig
from adaptive_gripper.locating.sources import (CompareLocator, factory, resolve_source,
                                               stage_agreement)
from adaptive_gripper.locating.stages import ADAPTING, APPROACH, LOCATED, LOCATING, stage_name
from adaptive_gripper.parts import make_part, preset
from adaptive_gripper.sim.backend import create_simulation
import numpy as np
import pytest
import yaml

DATA = Path(__file__).parent / 'data'


def load(name: str) -> dict:
    """Return a recorded trace."""
    return json.loads((DATA / f'motor_{name}.json').read_text())


def replay(trace: dict, config: 'ModelConfig | None' = None) -> tuple[ModelLocator, list]:
    """Feed a trace's samples to a fresh model; return it and the snapshot of every sample."""
    goal = trace['goal']
    part = make_part(goal['preset'], goal['shape'], goal['radius'], goal['length'],
                     goal['section'] if goal['shape'] == 'prism' else None)
    model = ModelLocator(config)
    model.start(0.0, part)
    snapshots = [model.update(t, angle, current, bool(limiting), bool(locked),
                              None if len(rest) == 0 or rest[0] < 0 else bool(rest[0]))
                 for t, angle, current, limiting, locked, *rest in trace['samples']]
    return model, snapshots


def onsets(history: list) -> dict:
    """Return the first onset of each stage name in a history."""
    first: dict = {}
    for stamp, stage in history:
        first.setdefault(stage if isinstance(stage, str) else stage_name(stage), stamp)
    return first


def every_stage(name: str, config: 'ModelConfig | None' = None) -> tuple:
    """Replay a trace that goes through every stage; return it, the snapshots and the onsets."""
    trace = load(name)
    model, snapshots = replay(trace, config)
    names = [stage_name(stage) for _, stage in model.machine.history]
    assert names == ['APPROACH', 'ADAPTING', 'LOCATING', 'LOCATED']
    return trace, snapshots, onsets(model.machine.history), onsets(trace['contacts'])


def test_joint_b_fixed_trace_goes_through_every_stage_and_locates_with_the_contacts():
    trace, snapshots, mine, theirs = every_stage('t1_joint_b_fixed')
    period = trace['period']
    # The model dates the stop to the first sample of the current's rise: at the part's arrival
    # at S. The contact source waits for full rank of its sensed supports, which T1 at a = 30 mm
    # reaches 6 periods after it touched S (the simulator's truth in this grasp): the model may be
    # up to that much earlier (docs/sim/sensorless.md, Validation), never more than 2 later.
    period_lead = 6 * period + 1e-9
    lead = (mine['LOCATED'] - mine['ADAPTING']) - (theirs['LOCATED'] - theirs['ADAPTING'])
    assert -period_lead <= lead <= 2 * period + 1e-9
    assert -period_lead <= mine['LOCATED'] - theirs['LOCATED'] <= 2 * period + 1e-9
    # the contact was on from the start (the plate rests on T1 at a = 30 mm)
    assert mine['ADAPTING'] <= theirs['ADAPTING']
    locating = [s for s in snapshots if s.stage == LOCATING]
    located = [s for s in snapshots if s.stage >= LOCATED]
    assert locating and located
    # rank from the placed supports: guide + wall leave the slide along X, the stop removes it
    # (the stop is felt a confirmation time before LOCATED is entered: rank 6 then)
    assert {s.rank for s in locating if s.distance_to_stop > 0} == {5}
    assert {s.rank for s in locating if s.distance_to_stop == 0} <= {6}
    assert all(s.rank == 6 and s.dof == 0 for s in located)
    np.testing.assert_allclose(np.abs(locating[0].free_motions[0][:3]), [1, 0, 0], atol=1e-9)
    gaps = [s.distance_to_stop for s in locating]
    assert gaps[0] > 0.02 and all(b <= a for a, b in zip(gaps, gaps[1:]))
    assert all(s.source == 'model' and s.contact_count > 0 for s in snapshots)
    assert abs(located[0].model_residual) < 0.04
    assert math.isnan(locating[0].model_residual)


def test_basic_trace_approaches_until_the_load_and_is_never_located_at_the_stall():
    trace = load('t2_basic')
    model, snapshots = replay(trace)
    mine, theirs = onsets(model.machine.history), onsets(trace['contacts'])
    # T2 lies 30 mm from S: the plate reaches it after 0.2 s; the spring load is felt later
    assert theirs['ADAPTING'] - 0.01 <= mine['ADAPTING'] <= theirs['ADAPTING'] + 0.15
    assert all(s.stage == APPROACH for s in snapshots if s.stamp < theirs['ADAPTING'])
    # With joint B free no load event comes at S; the stall at the end of the stroke is no
    # evidence: the stages end in LOCATING, the evidence says stroke_end, the gap is unknown.
    assert max(s.stage for s in snapshots) == LOCATING
    assert snapshots[-1].evidence == 'stroke_end' and math.isnan(snapshots[-1].distance_to_stop)
    assert 'end of its stroke' in model.refusal and model.stop_angle is None
    model, snapshots = replay(load('t1_joint_b_fixed'))
    assert snapshots[-1].stage >= LOCATED and snapshots[-1].evidence == 'load_step'


def test_cylinder_on_the_stop_is_located_with_its_own_turn_free():
    model, snapshots = replay(load('c_joint_b_fixed'))
    located = [s for s in snapshots if s.stage >= LOCATED]
    assert located
    # the goal says cylinder: its free turn about its own axis leaves it located
    assert all(s.observation.located and s.rank >= 5 for s in located)
    assert all(s.rank < 6 for s in snapshots if s.stage in (ADAPTING, LOCATING))


def test_a_goal_naming_another_part_is_never_located():
    trace = load('goal_t1_holds_t2_joint_b_fixed')
    # the part held reached the stop: the contact source located it
    assert 'LOCATED' in onsets(trace['contacts'])
    model, snapshots = replay(trace)
    assert all(s.stage < LOCATED for s in snapshots)
    assert model.stop_angle is None and math.isnan(model.residual)
    assert trace['outcome'] == 'stalled'


def test_no_load_stays_in_approach():
    trace = load('t2_basic')
    goal = trace['goal']
    part = make_part(goal['preset'], goal['shape'], goal['radius'], goal['length'],
                     goal['section'])
    model = ModelLocator()
    model.start(0.0, part)
    # the first 0.2 s of the T2 grasp: the plate has not reached the part yet
    for t, angle, current, limiting, locked in trace['samples']:
        if t < 0.2:
            assert model.update(t, angle, current, bool(limiting), bool(locked)).stage == APPROACH


def test_the_design_geometry_moves_the_plate_toward_the_stop_and_down():
    geometry = LinkageGeometry.from_config()
    assert geometry.rest_beta == pytest.approx(0.05)
    np.testing.assert_allclose(geometry.pad_segment(0.0, 0.0), geometry.pad, atol=1e-12)
    first, later = geometry.pad_segment(0.0), geometry.pad_segment(0.3)
    assert np.all(later[:, 0] < first[:, 0]) and np.all(later[:, 1] < first[:, 1])
    assert geometry.carrier(0.3)[0] < geometry.carrier(0.0)[0]
    outline = part_outline(preset('T1'))
    gaps = [geometry.touch_gap(angle, outline) for angle in np.linspace(0.0, 0.4, 9)]
    assert all(b < a for a, b in zip(gaps, gaps[1:]))
    # a T1 touching the resting plate lies about 30 mm from S (as spawned), within 5 mm
    assert abs(gaps[0] - 0.03) < 0.005


@pytest.mark.parametrize('part', [
    make_part('', 'prism', length=0.038, section=[(0, 0), (0.05, 0), (0.05, 0.06)]),
    make_part('', 'cylinder', radius=0.04, length=0.038),
    make_part('', 'prism', length=0.038, section=[(0, 0), (0.09, 0), (0.09, 0.02)]),
])
def test_a_part_the_geometry_cannot_hold_is_refused(part):
    with pytest.raises(ValueError, match='cannot hold'):
        check_part(LinkageGeometry.from_config(), part)
    with pytest.raises(ValueError):
        ModelLocator().start(0.0, part)


def test_the_model_needs_the_goals_part_and_the_presets_fit():
    with pytest.raises(ValueError, match='part of the goal'):
        ModelLocator().start(0.0, None)
    for name in ('T1', 'T2', 'C', 'P'):
        check_part(LinkageGeometry.from_config(), preset(name))


def test_bad_model_configuration_is_refused(tmp_path):
    with pytest.raises(ValueError, match='travel_ratios'):
        ModelConfig.from_file(travel_ratios={'basic': (0.9, 0.6, 0.4),
                                             'joint_b_fixed': (1, 1, 1)})
    with pytest.raises(ValueError, match='contact_time'):
        replace(ModelConfig.from_file(), contact_time=-1.0)
    # the file is the one source of the tuning: every key, none unknown
    shipped = yaml.safe_load(config_path('sensorless.yaml').read_text())
    del shipped['sensorless']['knee']
    shipped['sensorless']['kne'] = 1.5
    path = tmp_path / 'sensorless.yaml'
    path.write_text(yaml.safe_dump(shipped))
    with pytest.raises(ValueError, match=r'unknown sensorless key\(s\) kne; missing '
                                         r'sensorless key\(s\) knee') as bad:
        ModelConfig.from_file(str(path))
    assert '\n' not in str(bad.value)
    config = ModelConfig.from_file()
    assert set(config.free_current) == {'basic', 'joint_b_fixed'}
    assert all(len(rows) > 20 for rows in config.free_current.values())


def test_source_selection_follows_the_backends_sensing():
    assert resolve_source('auto', senses_contacts=True) == 'contacts'
    assert resolve_source('auto', senses_contacts=False) == 'model'
    assert resolve_source('model', senses_contacts=True) == 'model'
    with pytest.raises(ValueError, match='senses'):
        resolve_source('contacts', senses_contacts=False)
    with pytest.raises(ValueError, match='source must be'):
        resolve_source('camera', senses_contacts=True)
    with pytest.raises(ValueError):
        factory('camera')
    pair = factory('model', compare=True)()
    assert isinstance(pair, CompareLocator) and isinstance(pair.primary, ModelLocator)
    assert math.isnan(stage_agreement([]))


class Unmoving(GripperHardware):
    """A backend that senses no contacts and records every voltage commanded."""

    def __init__(self) -> None:
        self.voltages: list[float] = []

    design = 'adaptive'
    time_step = 0.004
    capabilities = Capabilities(senses_contacts=False, supply_voltage=12.0)

    def write(self, command: DriveCommand) -> None:
        if command.voltage is not None:
            self.voltages.append(command.voltage)

    def open_jaws(self) -> None:
        pass

    def read(self, time: float, period: float) -> HardwareState:
        return replace(self.state, stamp=time)

    @property
    def state(self) -> HardwareState:
        return HardwareState(stamp=0.0, motor=MotorReading(0.0, 0.0, 0.0, 0.0, 2.0, False),
                             joint_names=('joint_o',), joint_positions=(0.0,),
                             joint_velocities=(0.0,), joint_b_locked=False, contacts=None)

    def clear_faults(self) -> None:
        pass


def test_a_goal_the_model_cannot_follow_is_refused_before_the_motor_moves():
    hardware = Unmoving()
    loop = DriverLoop(hardware, locator_factory=factory('model'))
    tall = make_part('', 'prism', length=0.038, section=[(0, 0), (0.05, 0), (0.05, 0.06)])
    future = loop.submit_grasp(GraspGoal(part=tall, scheme='basic', max_current=2.0,
                                         timeout=5.0))
    loop.tick()
    outcome = future.result(timeout=1.0)
    assert not outcome.success and outcome.error_code == ERROR_INVALID_GOAL
    assert 'cannot hold' in outcome.message
    assert not any(hardware.voltages)


class WithoutContacts:
    """The simulated gripper as a backend that senses no contacts (a real drive's reading)."""

    def __init__(self, simulation) -> None:
        self.simulation = simulation
        self.reads = 0

    def __getattr__(self, name: str):
        return getattr(self.simulation, name)

    @property
    def capabilities(self) -> Capabilities:
        return replace(self.simulation.capabilities, senses_contacts=False)

    def read(self, time: float, period: float) -> HardwareState:
        self.reads += 1
        return replace(self.simulation.read(time, period), contacts=None)

    @property
    def state(self) -> HardwareState:
        return replace(self.simulation.state, contacts=None)


# It delegates the rest to the simulation, spawning included.
GripperHardware.register(WithoutContacts)
SimulationControls.register(WithoutContacts)


@pytest.fixture(scope='module')
def simulation():
    sim = create_simulation('adaptive')
    yield sim
    sim.close()


def test_a_backend_without_contacts_gets_the_model_and_locates_t1(simulation):
    backend = WithoutContacts(simulation)
    run = run_grasp(backend, preset('T1'), 'joint_b_fixed', 0.03, source='auto')
    assert run.success, run.message
    assert run.source == 'model'
    assert [name for _, name in run.stages] == ['APPROACH', 'ADAPTING', 'LOCATING', 'LOCATED']
    with pytest.raises(ValueError, match='senses'):
        run_grasp(backend, preset('T1'), 'joint_b_fixed', 0.03, source='contacts')


def test_compare_runs_both_sources_and_the_grasp_decides_on_the_selected_one(simulation):
    on_model = run_grasp(simulation, preset('T1'), 'joint_b_fixed', 0.03, source='model',
                         compare=True)
    on_contacts = run_grasp(simulation, preset('T1'), 'joint_b_fixed', 0.03)
    other = on_model.compare
    assert other['source'] == 'contacts' and on_model.success
    # the contact source beside the model saw the grasp the contact source decides alone
    assert [name for _, name in other['stages']] == [name for _, name in on_contacts.stages]
    # The model is located from the part's arrival at S, the contact source 6 periods later
    # (when its sensed supports reach full rank): those samples differ.
    assert other['stage_agreement'] > 0.85
    assert set(other['cost_per_tick']) == {'selected', 'other'}


def test_a_held_part_is_lost_when_the_jaws_close_to_their_end_stop():
    model = ModelLocator()
    end = model.geometry.motor_range[1]
    state = Unmoving().state
    assert not model.part_lost(state)
    closed = replace(state, motor=replace(state.motor, position=end))
    assert model.part_lost(closed)


#: What the motor alone locates, by the simulator's truth (Table I's presets; a, m). With joint B
#: free the motor shows no step at S: T1, T2 and C end stalled, unconfirmed. P meets S 29 mm
#: above its resting face and can turn about that contact (at 30 mm it does, in both schemes;
#: at 10 mm with joint B free it does not), which the motor cannot see: the model never calls
#: it located, its grasp ends stalled with its full rank unconfirmed.
LOCATED_ON_THE_MOTOR = {('T1', 'joint_b_fixed', 0.03), ('T2', 'joint_b_fixed', 0.03),
                        ('C', 'joint_b_fixed', 0.03)}
UNCONFIRMED_ON_S = {('P', 'basic', 0.01), ('P', 'basic', 0.03), ('P', 'joint_b_fixed', 0.03)}
TABLE_I_ON_THE_MOTOR = sorted(
    {(part, scheme, 0.03) for part in ('T1', 'T2', 'C') for scheme in ('basic', 'joint_b_fixed')}
    | UNCONFIRMED_ON_S)


@pytest.mark.parametrize('part, scheme, offset', TABLE_I_ON_THE_MOTOR)
def test_no_model_success_while_the_contacts_beside_it_have_the_part_off_s(simulation, part,
                                                                           scheme, offset):
    # A success of the model is located for the contact source beside it and, by the
    # simulator's truth as it answers, on S at full rank; else the grasp says stalled.
    run = run_grasp(simulation, preset(part), scheme, offset, source='model', compare=True)
    truth = support_truth(simulation)
    contacts = run.compare['stages']
    if run.success:
        assert contacts and contacts[-1][1] in ('LOCATED', 'CLAMPED'), contacts
        assert run.truth['on_stop'] and truth['full'], truth
    elif (part, scheme, offset) in UNCONFIRMED_ON_S:
        assert run.error == 'stalled' and 'full rank unconfirmed' in run.message, run.message
        final = run.final_state
        assert final['distance_to_stop'] == 0.0 and final['rank'] == 5, final
    else:
        assert run.error == 'stalled' and 'no sign of the stop S' in run.message
    assert run.success == ((part, scheme, offset) in LOCATED_ON_THE_MOTOR), run.message


@pytest.mark.parametrize('name, pivots', [('T1', False), ('T2', False), ('C', False),
                                          ('P', True)])
def test_a_part_meeting_s_above_its_resting_face_is_placed_on_s_short_of_full_rank(
        name, pivots):
    # The motor cannot see a part turn about a contact with S above its resting face: on S
    # the model places only the guide's end under S for it (rank 5), never LOCATED; a part
    # meeting S at the guide (the triangles' bottom corner) or a round one is placed seated.
    model = ModelLocator()
    model.start(0.0, preset(name))
    assert (model.pivot_height > PIVOT_HEIGHT) == pivots, model.pivot_height
    observation = model._observation(0.0, True, 0.3)
    assert observation.on_stop
    assert observation.located == (not pivots), observation.rank
    if pivots:
        assert observation.rank == 5 and abs(observation.free_motions[0][4]) > 0.9


def test_pivot_height_is_where_the_outline_meets_s_over_its_resting_face():
    square = np.array([[0.0, 0.0], [0.03, 0.0], [0.03, 0.03], [0.0, 0.03]])
    assert pivot_height(square, False) == 0.0
    kite = np.array([[0.0, 0.02], [0.01, 0.0], [0.03, 0.0], [0.03, 0.04]])
    assert pivot_height(kite, False) == pytest.approx(0.02)
    assert pivot_height(kite, True) == 0.0
