"""The stage machine: order of the stages, confirmation and hysteresis, location time."""

from dataclasses import dataclass

from adaptive_gripper.locating.stages import (ADAPTING, APPROACH, CLAMPED, FAILED, IDLE,
                                              LOCATED, LOCATING, stage_name, STAGE_NAMES,
                                              StageConfig, StageMachine)
import pytest


@dataclass
class Obs:
    """The attributes the machine reads (located: rank 6 on the stop; clamped: and held)."""

    clamp_touching: bool = False
    rank: int = 5
    reactions_positive: bool = False
    distance_to_stop: float = 0.03

    @property
    def located(self) -> bool:
        return self.rank == 6 and self.distance_to_stop == 0.0

    @property
    def clamped(self) -> bool:
        return self.located and self.reactions_positive


def feed(machine: StageMachine, samples: list, dt: float = 0.01, t0: float = 0.0) -> float:
    stamp = t0
    for obs in samples:
        stamp += dt
        machine.update(stamp, obs)
    return stamp


def grasp_samples() -> list:
    samples = [Obs()] * 10                                   # approach
    samples += [Obs(clamp_touching=True)] * 15               # adapting: part at rest
    samples += [Obs(True, 5, False, 0.03 - 0.0005 * k) for k in range(1, 59)]  # sliding
    samples += [Obs(True, 6, False, 0.0)] * 5                # on the stop
    samples += [Obs(True, 6, True, 0.0)] * 5                 # clamped
    return samples


def test_the_stages_come_in_order() -> None:
    machine = StageMachine()
    machine.start(0.0)
    feed(machine, grasp_samples())
    stages = [stage for _, stage in machine.history]
    assert stages == [APPROACH, ADAPTING, LOCATING, LOCATED, CLAMPED]
    times = [t for t, _ in machine.history]
    assert times == sorted(times)
    assert machine.stage == CLAMPED


def test_location_time_runs_from_first_contact_to_located() -> None:
    machine = StageMachine()
    machine.start(0.0)
    feed(machine, grasp_samples())
    assert machine.contact_time == pytest.approx(0.11)
    # Onset of rank 6 (not its confirmation): sample 84 at 0.84 s.
    assert machine.located_time == pytest.approx(0.84)
    assert machine.location_time == pytest.approx(0.73)


def test_a_blip_of_full_rank_is_not_located() -> None:
    machine = StageMachine(StageConfig(confirm_time=0.02))
    machine.start(0.0)
    feed(machine, [Obs(True)] * 5 + [Obs(True, 6, False, 0.0)] + [Obs(True)] * 5)
    assert machine.stage == ADAPTING


def test_full_rank_away_from_the_stop_is_not_located() -> None:
    machine = StageMachine()
    machine.start(0.0)
    feed(machine, [Obs(True, 6, True, 0.02)] * 20)
    assert machine.stage == ADAPTING and machine.located_time is None


def test_a_lost_clamp_falls_back_to_located_after_the_drop_time() -> None:
    machine = StageMachine(StageConfig(drop_time=0.05))
    machine.start(0.0)
    stamp = feed(machine, [Obs(True, 6, True, 0.0)] * 5)
    assert machine.stage == CLAMPED
    stamp = feed(machine, [Obs(True, 6, False, 0.0)] * 4, t0=stamp)
    assert machine.stage == CLAMPED
    stamp = feed(machine, [Obs(True, 6, False, 0.0)] * 2, t0=stamp)
    assert machine.stage == LOCATED and machine.located_time == pytest.approx(0.01)
    feed(machine, [Obs(True, 6, True, 0.0)] * 3, t0=stamp)
    assert machine.stage == CLAMPED


def test_a_short_loss_after_located_is_ignored_a_long_one_is_not() -> None:
    machine = StageMachine(StageConfig(drop_time=0.1))
    machine.start(0.0)
    stamp = feed(machine, [Obs(True, 6, False, 0.0)] * 5)
    assert machine.stage == LOCATED
    stamp = feed(machine, [Obs(True, 5, False, 0.0)] * 5, t0=stamp)
    assert machine.stage == LOCATED
    feed(machine, [Obs(True, 5, False, 0.0)] * 10, t0=stamp)
    assert machine.stage == LOCATING and machine.located_time is None


def test_failed_and_idle_are_left_only_by_start() -> None:
    machine = StageMachine()
    assert machine.update(0.0, Obs(True, 6)) == IDLE
    machine.start(0.0)
    machine.fail(0.1, 'no contact')
    assert machine.update(0.2, Obs(True, 6)) == FAILED and machine.failure == 'no contact'


def test_stage_names_match_the_contract() -> None:
    assert [STAGE_NAMES[k] for k in range(8)] == ['IDLE', 'APPROACH', 'ADAPTING', 'LOCATING',
                                                  'LOCATED', 'CLAMPED', 'RELEASING', 'FAILED']
    assert stage_name(LOCATED) == 'LOCATED'
    with pytest.raises(ValueError, match='unknown'):
        stage_name(9)


@pytest.mark.parametrize('kwargs', [{'confirm_time': -1.0}, {'speed_window': 0.0},
                                    {'moving_speed': float('nan')}])
def test_bad_stage_configuration_is_refused(kwargs: dict) -> None:
    with pytest.raises(ValueError):
        StageConfig(**kwargs)


def test_a_moving_onset_dates_locating_back_but_not_before_adapting() -> None:
    machine = StageMachine()
    machine.start(0.0)
    feed(machine, [Obs()] * 10)                     # approach until 0.10 s
    # The contact is known at 0.11 s, begun at 0.08 s; the part has moved since 0.09 s.
    sliding = [Obs(True, 5, False, 0.03 - 0.0005 * k) for k in range(1, 10)]
    stamp = 0.10
    for obs in sliding:
        stamp += 0.01
        machine.update(stamp, obs, contact_onset=0.08, moving_onset=0.09)
    assert [(round(t, 6), s) for t, s in machine.history] == [
        (0.0, APPROACH), (0.08, ADAPTING), (0.09, LOCATING)]
    # A moving onset before the contact began is held to the contact.
    early = StageMachine()
    early.start(0.0)
    stamp = 0.0
    for obs in [Obs()] * 10 + sliding:
        stamp += 0.01
        early.update(stamp, obs, contact_onset=0.08 if obs.clamp_touching else None,
                     moving_onset=0.01 if obs.clamp_touching else None)
    assert [round(t, 6) for t, s in early.history if s == LOCATING] == [0.08]
