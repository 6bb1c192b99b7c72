"""
Located from the motor alone only on evidence: load events, the switch at S, jams, drive readings.

The model source says LOCATED only on a load event whose motor angle agrees with the gap it
predicted from the first contact, or on the switch at S where one is fitted; a load far from S
ends ERROR_STOPPED_SHORT with the estimated gap; a stall at the end of the stroke is never a
LOCATED. The simulation reads its drive as a real one can (the current rounded to a resolution,
the current read after the encoder, a switch at S) and wedges a part where it lies
(``part_jam``).
"""

import json
import math

from adaptive_gripper.cli.main import main
from adaptive_gripper.control.grasp import ERROR_STALLED, ERROR_STOPPED_SHORT
from adaptive_gripper.experiments.run import run_grasp
from adaptive_gripper.hardware.design import load_config
from adaptive_gripper.hardware.interface import DriveCommand
from adaptive_gripper.locating.model import ModelLocator
from adaptive_gripper.locating.model_tuning import ModelConfig
from adaptive_gripper.locating.stages import ADAPTING, is_located, LOCATED, LOCATING
from adaptive_gripper.parts import preset
from adaptive_gripper.sim.backend import create_simulation
import pytest


def simulation(**readings):
    """Return the adaptive simulation with these ``readings:`` values."""
    config = load_config(None, 'adaptive')
    config['readings'] = dict(config.get('readings') or {}, **readings)
    return create_simulation('adaptive', config)


@pytest.fixture(scope='module')
def switched():
    """Return the simulated gripper with a switch in the face of S."""
    sim = simulation(stop_switch=True)
    yield sim
    sim.close()


@pytest.fixture(scope='module')
def plain():
    sim = create_simulation('adaptive')
    yield sim
    sim.close()


# --- the drive's readings -----------------------------------------------------------------------

def test_the_current_is_read_in_steps_of_the_resolution_after_the_encoder():
    sim = simulation(current_resolution=0.01, read_skew=0.002)
    try:
        capabilities = sim.capabilities
        assert capabilities.current_resolution == 0.01 and not capabilities.senses_stop
        sim.spawn_part(preset('T1'), 0.03)
        sim.write(DriveCommand(voltage=12.0, current_limit=2.0))
        stamp, states = sim.state.stamp, []
        for _ in range(60):
            stamp += 0.004
            states.append(sim.read(stamp, 0.004))
        motor = sim.joint_names.index('joint_o')
        for state in states:
            assert state.motor.current == pytest.approx(round(state.motor.current * 100) / 100,
                                                        abs=1e-12)
            assert state.stop_switch is None
        # Closing at about 0.8 rad/s: the encoder, read 2 of the tick's 4 ms before the rest,
        # lags the joint by about 1.6 mrad.
        lags = [s.joint_positions[motor] - s.motor.position for s in states[20:]]
        assert all(0.0005 < lag < 0.003 for lag in lags), lags
    finally:
        sim.close()


def test_the_switch_at_s_closes_when_the_part_touches_s(switched):
    assert switched.capabilities.senses_stop
    pairs = []

    def watch(wall, state, snapshot):
        pairs.append((state.stop_switch, switched.probe.stop_truth()[0]))
    run = run_grasp(switched, preset('T1'), 'joint_b_fixed', 0.03, on_progress=watch)
    assert run.success
    assert pairs[0] == (False, False) and pairs[-1] == (True, True)
    assert all(switch == touching for switch, touching in pairs)


@pytest.mark.parametrize('readings, words', [
    ({'current_resolution': -0.01}, 'current_resolution'),
    ({'read_skew': 0.2}, 'read_skew'),
    ({'stop_switch': 'yes'}, 'stop_switch'),
    ({'switch': True}, 'unknown readings'),
])
def test_bad_readings_are_refused_by_name(readings, words):
    config = load_config(None, 'adaptive')
    config['readings'] = readings
    with pytest.raises(ValueError, match=words):
        create_simulation('adaptive', config)


# --- a jam ---------------------------------------------------------------------------------------

def test_a_part_jam_wedges_the_part_and_the_drive_reports_nothing(plain):
    plain.spawn_part(preset('T1'), 0.03)
    with pytest.raises(ValueError, match='part_jam'):
        plain.reset()
        plain.inject_fault('part_jam')
    plain.spawn_part(preset('T1'), 0.03)
    before = plain.probe.gap()
    assert 'wedged' in plain.inject_fault('part_jam')
    plain.write(DriveCommand(voltage=12.0, current_limit=2.0, joint_b_locked=True))
    stamp = plain.state.stamp
    for _ in range(150):
        stamp += 0.004
        state = plain.read(stamp, 0.004)
    assert 'contact_link' in state.contacts['body']
    assert abs(plain.probe.gap() - before) < 0.5e-3
    assert state.faults == () and state.fault_kinds == ()
    plain.clear_faults()


def test_a_jammed_part_is_stopped_short_on_the_motor_with_its_estimated_gap(plain):
    run = run_grasp(plain, preset('T1'), 'joint_b_fixed', 0.03, source='model', timeout=3.0,
                    fault='part_jam')
    assert not run.success
    assert run.error_code == ERROR_STOPPED_SHORT and run.error == 'stopped_short'
    assert 'mm from S' in run.message
    # T1 lies 30 mm from S: the gap the model held is a few mm to tens of mm, not 0, not NaN.
    gap = run.final_state['distance_to_stop']
    assert gap is not None and 0.004 < gap < 0.04, run.final_state
    assert not run.truth['on_stop']


def test_simulate_injects_a_fault_as_the_service_does(capsys):
    assert main(['simulate', '--part', 'T1', '--scheme', 'joint_b_fixed', '--fault',
                 'part_jam', '--timeout', '2', '--json']) == 1
    result = json.loads(capsys.readouterr().out)
    assert not result['success'] and result['error'] in ('timeout', 'stalled')
    assert not result['truth']['on_stop']
    assert main(['simulate', '--part', 'T1', '--fault-after', '0.1']) == 2
    assert '--fault KIND' in capsys.readouterr().err
    assert main(['simulate', '--part', 'T1', '--fault', 'part_jam', '--fault-after', '-1']) == 2
    with pytest.raises(SystemExit) as exited:
        main(['simulate', '--part', 'T1', '--fault', 'meteor'])
    assert exited.value.code == 2


# --- evidence ------------------------------------------------------------------------------------

def test_a_stall_at_the_end_of_the_stroke_is_never_located(plain):
    seen = []
    run = run_grasp(plain, preset('T1'), 'basic', 0.03, source='model',
                    on_progress=lambda wall, state, snapshot: seen.append(snapshot))
    assert not run.success and run.error_code == ERROR_STALLED
    assert 'end of its stroke' in run.message and 'unconfirmed' in run.message
    assert not any(is_located(snapshot.stage) for snapshot in seen)
    ended = [s for s in seen if s.evidence == 'stroke_end']
    assert ended and all(math.isnan(s.distance_to_stop) for s in ended)


def test_with_the_switch_joint_b_free_is_located_on_s(switched):
    seen = []
    run = run_grasp(switched, preset('T1'), 'basic', 0.03, source='model', compare=True,
                    on_progress=lambda wall, state, snapshot: seen.append(snapshot))
    assert run.success, run.message
    assert run.truth['on_stop']
    assert seen[-1].evidence == 'stop_switch' and seen[-1].stage >= LOCATED
    # The contact source beside it located the same grasp, within 10 control periods.
    assert run.compare['location_time'] is not None
    assert abs(run.location_time - run.compare['location_time']) <= 10 * 0.004 + 1e-9


def test_with_the_switch_another_part_on_s_is_not_the_goals(switched):
    # T2 held, T1 named: T2 is 19 mm lower, the plate meets it where a T1 would lie far from S.
    run = run_grasp(switched, preset('T2'), 'basic', 0.03, source='model', timeout=5.0,
                    goal_part=preset('T1'))
    assert not run.success and run.error_code == ERROR_STALLED
    assert 'not the goal' in run.message
    assert run.truth['on_stop']


class Drive:
    """Samples of a drive for a model: the free-running current plus a load, 4 ms apart."""

    def __init__(self, model: ModelLocator, locked: bool = True, read=None) -> None:
        self.model = model
        # How the drive reads the current (None: exactly).
        self.read = read or (lambda current: current)
        self.locked = locked
        self.scheme = 'joint_b_fixed' if locked else 'basic'
        self.stamp = 0.0
        self.angle = 0.0

    def run(self, until: float, load: float, switch=None, limiting=False, speed=0.8):
        """Close to ``until`` rad at ``speed`` rad/s with ``load`` A above free running."""
        snapshots = []
        while self.angle < until - 1e-9:
            self.stamp += 0.004
            self.angle = min(until, self.angle + speed * 0.004)
            free = self.model.free_current(self.scheme, self.stamp, self.angle)
            snapshots.append(self.model.update(self.stamp, self.angle, self.read(free + load),
                                               limiting, self.locked, switch))
        return snapshots

    def hold(self, seconds: float, load: float, switch=None):
        """Stand still for ``seconds`` with ``load`` above free running."""
        snapshots = []
        for _ in range(int(round(seconds / 0.004))):
            self.stamp += 0.004
            free = self.model.free_current(self.scheme, self.stamp, self.angle)
            snapshots.append(self.model.update(self.stamp, self.angle, self.read(free + load),
                                               False, self.locked, switch))
        return snapshots


def closing(locked: bool = True, until: float = 0.12, load: float = 0.03, **switch):
    """
    Return a model started on T1 and its drive, run free to 0.05 rad, then to ``until``.

    ``load``: A above free running on the second run; ``switch``: the switch reading of both.
    """
    model = ModelLocator()
    model.start(0.0, preset('T1'))
    drive = Drive(model, locked=locked)
    drive.run(0.05, 0.0, **switch)
    drive.run(until, load, **switch)
    return model, drive


def stop_angle(model: ModelLocator, scheme: str) -> float:
    """Return the motor angle at which the model predicts the part on S (its nominal ratio)."""
    angle = model.contact_angle
    while model._gaps(angle, scheme)[0] > 0:
        angle += 1e-3
    return angle


def test_a_load_step_where_the_first_contact_says_s_is_located():
    model, drive = closing()
    assert model.contact_angle is not None
    target = stop_angle(model, 'joint_b_fixed')
    drive.run(target, 0.03)
    snapshots = drive.run(target + 0.01, 0.3) + drive.hold(0.05, 0.3)
    assert model.evidence == 'load_step' and snapshots[-1].stage == LOCATED
    assert abs(model.residual) < 0.02
    assert snapshots[-1].distance_to_stop == 0.0


def test_a_load_step_far_from_s_is_stopped_short_with_its_gap_held():
    model, drive = closing()
    predicted = model._gaps(0.12, 'joint_b_fixed')[0]
    assert predicted > 0.01
    snapshots = drive.run(0.125, 0.5) + drive.hold(0.2, 0.5)
    assert model.evidence == 'stopped_short' and 'short of the stop S' in model.refusal
    assert not any(is_located(s.stage) for s in snapshots)
    assert snapshots[-1].distance_to_stop == pytest.approx(predicted, abs=0.003)


def test_the_switch_locates_and_its_opening_unlocates_at_once():
    model, drive = closing(locked=False, until=0.15, load=0.01, switch=False)
    assert model.contact_angle is not None
    target = stop_angle(model, 'basic')
    drive.run(target, 0.01, switch=False)
    held = drive.hold(0.05, 0.01, switch=True)
    assert held[-1].stage == LOCATED and held[-1].evidence == 'stop_switch'
    opened = drive.hold(0.1, 0.01, switch=False)
    assert all(s.evidence == '' and math.isnan(s.distance_to_stop) for s in opened)
    assert not opened[0].observation.located
    assert opened[-1].stage == LOCATING
    again = drive.hold(0.05, 0.01, switch=True)
    assert again[-1].stage == LOCATED and again[-1].evidence == 'stop_switch'


def test_joint_b_locked_with_the_switch_the_step_confirms_the_part_on_s_since_the_switch():
    onsets = {}
    for step in (True, False):
        model, drive = closing(switch=False)
        target = stop_angle(model, 'joint_b_fixed')
        drive.run(target, 0.03, switch=False)
        closed = drive.stamp + 0.004
        # The switch closes as the part touches S; the contour presses it on 12 ms later.
        touching = drive.hold(0.012, 0.03, switch=True)
        assert all(s.evidence == '' and s.stage == LOCATING for s in touching)
        pressed = drive.stamp + 0.004
        held = drive.hold(0.2, 0.3 if step else 0.03, switch=True)
        assert held[-1].stage == LOCATED and held[-1].evidence == 'stop_switch'
        onsets[step] = model.machine.located_time
        # Located since the switch closed, as the contacts' supports reach full rank on touch.
        assert onsets[step] == pytest.approx(closed, abs=1e-9)
        first = next(s for s in held if s.evidence == 'stop_switch')
        # The step decides at once, its absence after seat_time.
        assert first.stamp == pytest.approx(pressed if step else closed + model.config.seat_time,
                                            abs=0.0041)


def read_in_steps(step: float):
    """Return a drive's reading of a current in steps of ``step`` A (a RoboClaw's: 0.01)."""
    return lambda current: round(current / step) * step


def test_a_drive_read_in_steps_sees_a_load_of_one_step_as_the_fine_drive_does():
    fine, coarse = ModelLocator(), ModelLocator(current_resolution=0.01)
    onsets = []
    for model, read in ((fine, None), (coarse, read_in_steps(0.01))):
        model.start(0.0, preset('T1'))
        drive = Drive(model, read=read)
        drive.run(0.05, 0.0)
        drive.run(0.3, 0.0)
        assert model.contact_angle is None
        drive.run(0.5, 0.012)
        assert model.contact_angle is not None
        onsets.append(model.contact_onset)
    # The coarse drive compares its reading with the free-running current read in the same
    # steps: a load of one step shows as one step, in the same control period.
    assert abs(onsets[0] - onsets[1]) <= 0.004 + 1e-9
    with pytest.raises(ValueError, match='current_resolution'):
        ModelLocator(current_resolution=-1.0)


def test_the_thresholds_have_the_drives_resolution_as_their_floor():
    coarse = ModelLocator(current_resolution=0.01)
    assert coarse._contact_current == {'basic': 0.01, 'joint_b_fixed': 0.01}
    assert coarse._stop_current['joint_b_fixed'] == 0.12
    # A load of 8 mA, above the fine threshold (6 mA) but below one step, read exactly (no
    # drive reads so): the coarse model does not take it for a contact where the free-running
    # current lies on a step.
    coarse.start(0.0, preset('T1'))
    drive = Drive(coarse)
    drive.run(0.05, 0.0)
    while drive.angle < 0.5:
        drive.stamp += 0.004
        drive.angle += 0.8 * 0.004
        coarse.update(drive.stamp, drive.angle, 0.15 + 0.008, False, True)
    assert coarse.contact_angle is None


def test_a_tuning_file_with_require_step_or_an_unknown_key_is_refused(tmp_path):
    from adaptive_gripper.files import config_path
    shipped = config_path('sensorless.yaml').read_text()
    path = tmp_path / 'old.yaml'
    path.write_text(shipped.replace('  knee:', '  require_step: false\n  knee:'))
    with pytest.raises(ValueError, match='require_step is no more'):
        ModelConfig.from_file(str(path))
    path.write_text(shipped.replace('  knee:', '  stop_switch: 3\n  knee:'))
    with pytest.raises(ValueError, match='unknown sensorless key'):
        ModelConfig.from_file(str(path))


def test_locating_stays_below_located_until_the_stop(plain):
    seen = []
    run_grasp(plain, preset('T2'), 'joint_b_fixed', 0.03, source='model',
              on_progress=lambda wall, state, snapshot: seen.append(snapshot))
    first = next(i for i, s in enumerate(seen) if s.stage >= LOCATED)
    assert all(s.evidence == '' for s in seen[:first - 6])
    assert any(s.stage == LOCATING for s in seen[:first])
    assert seen[first].evidence == 'load_step'


def step_once(drive: Drive, load: float):
    """One control sample of ``drive`` closing at 0.8 rad/s with ``load`` A above free running."""
    return drive.run(drive.angle + 0.0032, load)[-1]


def test_a_first_contact_is_dated_where_its_load_began_to_rise():
    model, drive = closing(until=0.3, load=0.0)
    # Flat, then a load that creeps past the threshold (6 mA) two samples after it rose above
    # half of it.
    step_once(drive, 0.001)
    before = drive.stamp
    rising = []
    for load in (0.0035, 0.005, 0.0065, 0.008):
        step_once(drive, load)
        rising.append(drive.stamp)
    drive.run(drive.angle + 0.1, 0.012)
    assert model.contact_angle is not None
    assert model.contact_onset == pytest.approx(rising[0], abs=1e-9)
    assert model.contact_onset > before


def test_a_step_at_s_is_dated_where_its_rise_began_not_in_the_slow_ramp_before_it():
    model, drive = closing()
    target = stop_angle(model, 'joint_b_fixed')
    # Started so that the step is read at the angle the first contact predicts (the ramp and
    # the rise take 0.03 rad).
    drive.run(target - 0.03, 0.03)
    # A slow ramp (1 mA a sample, as the contour conforms) and then the step.
    for k in range(6):
        step_once(drive, 0.03 + 0.001 * k)
    last_flat = drive.stamp
    rise = []
    for load in (0.05, 0.09, 0.15, 0.2, 0.25):
        step_once(drive, load)
        rise.append(drive.stamp)
    held = drive.hold(0.1, 0.25)
    assert held[-1].stage == LOCATED and held[-1].evidence == 'load_step'
    assert model.machine.located_time == pytest.approx(rise[0], abs=1e-9)
    assert model.machine.located_time > last_flat


def test_the_model_is_locating_from_the_sample_its_contact_angle_was_read_on():
    # The part is dragged from the contact angle on: Stage 2 begins on the sample that angle
    # was read on, not contact_time later, when the load has lasted long enough to be a contact.
    model = ModelLocator()
    model.start(0.0, preset('T1'))
    drive = Drive(model)
    drive.run(0.05, 0.0)
    angles = {}
    while model.contact_angle is None:
        drive.run(drive.angle + 0.0032, 0.03)
        angles[round(drive.stamp, 6)] = drive.angle
    read = drive.stamp
    drive.run(0.2, 0.03)
    onsets = {stage: t for t, stage in model.machine.history}
    assert model.contact_angle == angles[round(model.moving_onset, 6)]
    assert read - model.moving_onset >= model.config.contact_time - 1e-9
    assert onsets[LOCATING] == pytest.approx(model.moving_onset, abs=1e-9)
    assert onsets[ADAPTING] <= onsets[LOCATING]
    assert model.machine.stage == LOCATING


def test_the_validation_counts_jams_misses_and_wrong_part_goals_apart():
    from adaptive_gripper.experiments.sensorless import cases, Comparison, summary, TRAPS

    def result(located, on_s, residual, goal_other=False):
        return Comparison(label='', scheme='basic', success={'model': located, 'contacts': True},
                          error={'model': '', 'contacts': ''},
                          location_time={'model': 0.3, 'contacts': 0.3}, agreement=1.0,
                          agreement_merged=1.0, ticks=10, cost={'model': 0.0, 'contacts': 0.0},
                          residual=residual, refusal='', truth_on_stop=on_s,
                          goal_other=goal_other,
                          stage_runs=[['CLAMPED', 'LOCATED', 7, 2],
                                      ['LOCATING', 'ADAPTING', 3, 1]])
    results = [result(True, True, -0.05), result(True, True, 0.02),        # true grasps
               result(True, True, 0.11, True), result(False, True, 0.4, True),  # wrong part
               result(True, False, -0.3),                                    # a jam located
               result(False, False, math.nan)]                               # a miss
    kinds = ['random', 'table', 'wrong_part', 'wrong_part', 'jam', 'miss']
    numbers = summary(results, kinds)
    assert numbers['jams'] == 4 and numbers['false_located'] == 2
    assert numbers['jams_and_misses'] == {'wrong_part': 2, 'miss': 1, 'jam': 1}
    assert numbers['jams_and_misses_located'] == 1 and numbers['wrong_part_located'] == 1
    assert numbers['false_located_by_kind'] == {'wrong_part': 1, 'miss': 0, 'jam': 1}
    assert numbers['wrong_part_residuals'] == [0.11]
    assert numbers['true_residual_range'] == [-0.05, 0.02]
    assert numbers['false_located_off_s'] == 1
    # Only over the true grasps: 2 x 2 and 2 x 1 samples.
    assert numbers['stage_disagreement'] == {'CLAMPED / LOCATED': 4, 'LOCATING / ADAPTING': 2}
    # The validation's own cases: 16 wrong-part goals, 4 out of reach, 8 wedged.
    made = [case.kind for case in cases(0, 8)]
    assert {kind: made.count(kind) for kind in TRAPS} == {'wrong_part': 16, 'miss': 4, 'jam': 8}


def test_the_validation_counts_located_on_s_short_of_full_rank_by_the_truth():
    from adaptive_gripper.experiments.sensorless import Comparison, summary

    def result(scheme, located, on_s, full, contacts=(True, True, True)):
        return Comparison(label='', scheme=scheme,
                          success={'model': located, 'contacts': contacts[0]},
                          error={'model': '', 'contacts': ''},
                          location_time={'model': 0.3, 'contacts': 0.3}, agreement=1.0,
                          agreement_merged=1.0, ticks=10, cost={'model': 0.0, 'contacts': 0.0},
                          residual=0.0, refusal='', truth_on_stop=on_s,
                          truth_on_stop_contacts=contacts[1],
                          truth_rank={'model': 6 if full else 5,
                                      'contacts': 6 if contacts[2] else 5},
                          truth_full={'model': full, 'contacts': contacts[2]})
    results = [result('basic', True, True, True),              # located at full rank
               result('basic', True, True, False),             # on S, a support missing
               result('joint_b_fixed', True, True, False),     # the same with joint B locked
               result('joint_b_fixed', True, False, False),    # off S: counted as off S only
               result('basic', False, True, False),            # not located: no claim
               # The contact source located short of full rank: its check counts it.
               result('basic', True, True, True, contacts=(True, True, False)),
               # A jam located on S short of full rank is a false located, not a grasp.
               result('basic', True, True, False)]
    numbers = summary(results, ['random'] * 6 + ['jam'])
    assert numbers['model_located_short_of_full_rank'] == 2
    assert numbers['model_located_off_s'] == 1 and numbers['model_located_false'] == 3
    assert numbers['contacts_located_short_of_full_rank'] == 1
    schemes = numbers['by_scheme']
    assert schemes['basic']['model_located_short_of_full_rank'] == 1
    assert schemes['joint_b_fixed']['model_located_short_of_full_rank'] == 1
    assert schemes['joint_b_fixed']['model_located_false'] == 2
    # A result without the truth of its rank (an older record) is not counted short.
    older = [dict(result('basic', True, True, True).__dict__, truth_full={})]
    assert summary([Comparison(**older[0])], ['table'])['model_located_short_of_full_rank'] == 0


@pytest.mark.parametrize('name, full', [('T1', 6), ('C', 5)])
def test_the_truth_of_the_rank_is_full_on_s_and_short_of_it_before_the_grasp(plain, name, full):
    from adaptive_gripper.experiments.sensorless import support_truth
    plain.spawn_part(preset(name), 0.03)
    # Lying on the guide and the wall, 30 mm from S: the motion toward S is free (the faceted
    # hull of a cylinder lies on a facet: rank 5, but its free motion is no turn about its axis).
    lying = support_truth(plain)
    assert lying['full_rank'] == full and not lying['full'] and lying['rank'] <= 5
    run = run_grasp(plain, preset(name), 'joint_b_fixed', 0.03, source='contacts')
    assert run.success and run.truth['on_stop']
    assert lying['supports']['stop'] == 0 and lying['supports']['guide'] > 0
    held = support_truth(plain)
    assert {k: held[k] for k in ('rank', 'full_rank', 'full')} == {
        'rank': full, 'full_rank': full, 'full': True}
    assert held['supports']['stop'] > 0
