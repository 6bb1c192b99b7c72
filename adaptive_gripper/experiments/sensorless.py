"""
The sensorless (model) source against the contact source in simulation.

``python -m adaptive_gripper.experiments.sensorless calibrate`` records the drive's free-running
current (a stroke without a part, each scheme) into ``config/sensorless.yaml``: what a real
gripper records once at commissioning. ``bench/validate_sensorless.py`` runs the validation:
Table I, randomized custom parts and offsets, and jam and miss cases, each grasp deciding on
the model with the contact source beside it (:class:`~adaptive_gripper.locating.sources.
CompareLocator`), and prints the numbers of the issue.
"""

from dataclasses import dataclass, field
import math
from typing import Any

from adaptive_gripper.control.clock import SimulatedClock
from adaptive_gripper.experiments.run import driver_settings, run_grasp
from adaptive_gripper.locating.linkage import LinkageGeometry
from adaptive_gripper.locating.observer import ContactObserver
from adaptive_gripper.locating.sources import CompareLocator, factory
from adaptive_gripper.locating.stages import LOCATED, stage_name
from adaptive_gripper.parts import make_part, PartSpec, same_part
from adaptive_gripper.sim.backend import SimulatedGripper
import numpy as np

#: Width of the angle bins of the free-running current, rad.
CALIBRATION_BIN = 0.02


def free_running_current(gripper: SimulatedGripper, locked: bool, voltage: float = 12.0,
                         current_limit: float = 2.0, period: float = 0.004,
                         settle: float = 0.15, transient: float = 0.06
                         ) -> tuple[list[tuple[float, float]], list[tuple[float, float]]]:
    """
    Close the empty gripper once and return its current against the motor angle.

    :param locked: joint B locked (scheme joint_b_fixed)
    :param period: the control period, s (the samples the model reads)
    :param transient: the start transient, recorded by time, s
    :return: ((angle rad, mean current A), ...) in bins of :data:`CALIBRATION_BIN` after the
        transient up to the end stop, and ((time since the start s, current A), ...) during it
    """
    start_rows = []
    gripper.reset()
    clock = SimulatedClock()
    gripper.read(*clock.tick(settle))
    gripper.set_current_limit(current_limit)
    gripper.set_joint_b_locked(locked)
    gripper.set_voltage(voltage)
    bins: dict[int, list[float]] = {}
    start = gripper.state.stamp
    end = LinkageGeometry.from_config().motor_range[1] - 0.05
    for _ in range(int(3.0 / period)):
        state = gripper.read(*clock.tick(period))
        motor = state.motor
        if motor.position >= end:
            break
        elapsed = state.stamp - start
        if elapsed <= transient + 1e-9:
            start_rows.append((round(elapsed, 6), round(motor.current, 5)))
        if elapsed < transient or motor.limiting:
            continue
        bins.setdefault(int(motor.position // CALIBRATION_BIN), []).append(motor.current)
    gripper.set_voltage(0.0)
    return [(round((k + 0.5) * CALIBRATION_BIN, 4), round(sum(v) / len(v), 5))
            for k, v in sorted(bins.items())], start_rows


@dataclass
class Comparison:
    """
    One case grasped twice: deciding on the contact source, then on the model (times in s).

    Each grasp runs the other source beside it on the same samples. The simulation is
    deterministic, so both grasps are the same physics until the first one ends.

    :param label: what was grasped
    :param scheme: 'basic' or 'joint_b_fixed'
    :param success: each grasp's outcome, by the source it decided on: {'model': ..,
        'contacts': ..}
    :param error: each grasp's failure name ('' on success)
    :param location_time: each source's first contact until located, from its stage onsets
        in the grasp that decided on it (None: not located)
    :param agreement: share of the samples of the model's grasp on which both give the same
        stage
    :param agreement_merged: ... counting LOCATED and CLAMPED as one
    :param ticks: control samples of the model's grasp
    :param cost: each source's wall time per sample over both grasps, s
    :param residual: the model's measured minus predicted stop angle, rad (nan: none felt)
    :param refusal: the model's reason for not taking a load as the stop ('' none)
    :param evidence: what the model's last state said the part's place rests on
    :param truth_on_stop: the simulator's truth as the model's grasp answered: the part
        touches S (for validation only)
    :param goal_other: the goal names another part than the one held
    :param stage_runs: the runs of samples of the model's grasp on which the sources give
        different stages: [[contact stage, model stage, first sample, samples], ...]
    :param ranks: each source's rank on the last sample of the model's grasp
    :param arrival_tick: the sample of the model's grasp on which the part first touched S by
        the simulator's truth (None: never; for validation only)
    :param contact: the model's first contact and stop: {'angle': rad, 'onset': s since the
        start, 'gap': the estimated initial gap m, 'stop_angle': rad} (None: not read)
    :param arrival_lag: each source's located onset less the instant the part first touched
        S by the simulator's truth, in the grasp that decided on it, s (None: not located or
        never on S; for validation only)
    :param truth_on_stop_contacts: :attr:`truth_on_stop` of the grasp that decided on the
        contacts
    :param truth_rank: the simulator's truth as each source's grasp answered: the rank of the
        support matrix of the part's supports (its contacts with the guide, the wall and S
        in the engine; None: no part; see :func:`support_truth`; for validation only)
    :param truth_full: ... whether that is the part's full rank: 6, or 5 with the one free
        motion the part's own symmetry (a cylinder's turn about its axis)
    :param full_rank: the part's full rank, 6 (5 for a cylinder)
    :param truth_supports: ... the number of the part's supports on the guide, the wall and S
    :param truth_free: ... the motions they leave free (rows [vx, vy, vz, wx, wy, wz])
    """

    label: str
    scheme: str
    success: dict
    error: dict
    location_time: dict
    agreement: float
    agreement_merged: float
    ticks: int
    cost: dict
    residual: float
    refusal: str
    evidence: str = ''
    truth_on_stop: bool = False
    goal_other: bool = False
    arrival_lag: dict = field(default_factory=dict)
    stage_runs: list = field(default_factory=list)
    ranks: dict = field(default_factory=dict)
    arrival_tick: 'int | None' = None
    contact: dict = field(default_factory=dict)
    truth_on_stop_contacts: bool = False
    truth_rank: dict = field(default_factory=dict)
    truth_full: dict = field(default_factory=dict)
    full_rank: int = 6
    truth_supports: dict = field(default_factory=dict)
    truth_free: dict = field(default_factory=dict)

    def as_dict(self) -> dict:
        """Return the fields as plain JSON values."""
        return dict(self.__dict__)


def _grasp(gripper: SimulatedGripper, goal: PartSpec, spawned: PartSpec, scheme: str,
           offset: float, source: str, timeout: float, pinned: bool = False,
           model_config: Any = None
           ) -> tuple[Any, CompareLocator, 'float | None', dict]:
    """
    Grasp once deciding on ``source`` with the other beside it.

    ``pinned``: the part is wedged where it lies from the grasp's first control period on (the
    ``part_jam`` fault of ``sim/inject_fault``).

    :return: (the run, the locator, ``arrival``: the first control period's stamp on which the
        simulator's truth has the part touch S (None: never), the truth of the part's supports
        as the grasp answered (:func:`support_truth`)); the truths for validation only
    """
    made: list[CompareLocator] = []
    arrival: list[float] = []

    def watch(_wall: float, state: Any, _snapshot: Any) -> None:
        if not arrival and gripper.probe.stop_truth()[0]:
            arrival.append(state.stamp)
    build = factory(source, compare=True, model_config=model_config,
                    current_resolution=gripper.capabilities.current_resolution)

    def tracked() -> CompareLocator:
        made.append(build())
        return made[-1]
    run = run_grasp(gripper, spawned, scheme, offset, timeout=timeout, locator_factory=tracked,
                    goal_part=None if same_part(goal, spawned) else goal,
                    fault='part_jam' if pinned else '', on_progress=watch)
    # Nothing has stepped the simulation since the grasp answered.
    return run, made[-1], arrival[0] if arrival else None, support_truth(gripper)


def support_truth(gripper: SimulatedGripper) -> dict:
    """
    Return the simulator's truth of the part's supports now (validation only: no source reads it).

    The part's contacts in the engine (as the contact source reads them) analysed as the
    contact source does (:class:`~adaptive_gripper.locating.
    observer.ContactObserver`), with the part's true pose: its true gap to S and, for a
    cylinder, its true axis.

    :return: {'rank': the rank of the support matrix of the supports on the guide, the wall and
        S (None: no part in the gripper), 'full_rank': the part's full rank, 6 or 5 for a
        cylinder, 'full': the rank is full: 6, or 5 with the one free motion the cylinder's
        turn about its own axis, 'supports': the number of supports on each of the guide, the
        wall and S, 'free': the motions the supports leave free, rows [vx, vy, vz, wx, wy, wz]
        about S rounded to 0.01 (a part tipping about its edge on S: wy with vx; off the
        wall: vy)}
    """
    if gripper.part_body is None:
        return {'rank': None, 'full_rank': 6, 'full': False, 'supports': {}, 'free': []}
    probe = gripper.probe
    symmetry = probe.symmetry()
    observation = ContactObserver().observe(
        gripper.state.stamp, gripper.scene.contacts(gripper.part_body),
        max(0.0, probe.stop_truth()[1]), symmetry=symmetry)
    bodies = observation.support_bodies
    return {'rank': observation.rank, 'full_rank': 6 if symmetry is None else 5,
            'full': observation.rank == 6 or observation.symmetric_free,
            'supports': {name: bodies.count(name) for name in ('guide', 'wall', 'stop')},
            'free': np.round(observation.free_motions, 2).tolist()}


def compare(gripper: SimulatedGripper, goal: PartSpec, spawned: PartSpec, scheme: str,
            offset: float, label: str, timeout: float = 3.0, pinned: bool = False,
            model_config: Any = None) -> Comparison:
    """
    Grasp ``spawned`` at ``offset`` for a goal naming ``goal``, on contacts then the model.

    :param pinned: the part is wedged where it lies (the ``part_jam`` fault): a jam short of S
    :param model_config: the model's :class:`~adaptive_gripper.locating.model.ModelConfig`
        (None: the packaged one)
    """
    runs = {source: _grasp(gripper, goal, spawned, scheme, offset, source, timeout, pinned,
                           model_config)
            for source in ('contacts', 'model')}
    times = {source: locator.primary.machine.location_time
             for source, (_, locator, _, _) in runs.items()}
    lags = {source: (None if arrival is None or locator.primary.machine.located_time is None
                     else locator.primary.machine.located_time - arrival)
            for source, (_, locator, arrival, _) in runs.items()}
    run, locator, _, _ = runs['model']
    truths = {source: truth for source, (_, _, _, truth) in runs.items()}
    pairs = [(a.stage, b.stage) for _, a, b in locator.samples if b is not None]
    merged = [(min(a, LOCATED), min(b, LOCATED)) for a, b in pairs]
    ticks = {source: max(1, len(one.samples)) for source, (_, one, _, _) in runs.items()}
    total = sum(ticks.values())
    model_cost = (runs['model'][1].cost['primary'] + runs['contacts'][1].cost['shadow']) / total
    contact_cost = (runs['model'][1].cost['shadow']
                    + runs['contacts'][1].cost['primary']) / total
    model = locator.primary
    last = locator.samples[-1][1] if locator.samples else None
    arrival = runs['model'][2]
    arrival_tick = (None if arrival is None else
                    next((k for k, (stamp, _, _) in enumerate(locator.samples)
                          if stamp >= arrival - 1e-9), None))
    shadow_last = locator.samples[-1][2] if locator.samples else None
    return Comparison(
        label=label, scheme=scheme,
        success={source: one.success for source, (one, _, _, _) in runs.items()},
        error={source: one.error for source, (one, _, _, _) in runs.items()}, location_time=times,
        agreement=sum(a == b for a, b in pairs) / len(pairs) if pairs else math.nan,
        agreement_merged=sum(a == b for a, b in merged) / len(merged) if merged else math.nan,
        ticks=len(locator.samples), cost={'model': model_cost, 'contacts': contact_cost},
        residual=float(model.residual), refusal=model.refusal,
        evidence=getattr(last, 'evidence', ''), truth_on_stop=bool(run.truth['on_stop']),
        goal_other=not same_part(goal, spawned), arrival_lag=lags,
        stage_runs=_disagreements(pairs), arrival_tick=arrival_tick,
        contact={'angle': model.contact_angle, 'gap': model.initial_gap,
                 'stop_angle': model.stop_angle,
                 'onset': (None if model.contact_onset is None
                           else model.contact_onset - model.machine.history[0][0])},
        ranks={'model': getattr(last, 'rank', None),
               'contacts': getattr(shadow_last, 'rank', None)},
        truth_on_stop_contacts=bool(runs['contacts'][0].truth['on_stop']),
        truth_rank={source: truth['rank'] for source, truth in truths.items()},
        truth_full={source: truth['full'] for source, truth in truths.items()},
        full_rank=truths['model']['full_rank'],
        truth_supports={source: truth['supports'] for source, truth in truths.items()},
        truth_free={source: truth['free'] for source, truth in truths.items()})


def _disagreements(pairs: list[tuple[int, int]]) -> list[list]:
    """Return the runs of (model, contact) stage pairs that differ: [[contact, model, k, n]]."""
    runs: list[list] = []
    for k, (model, contact) in enumerate(pairs):
        if model == contact:
            continue
        names = [stage_name(contact), stage_name(model)]
        if runs and runs[-1][:2] == names and runs[-1][2] + runs[-1][3] == k:
            runs[-1][3] += 1
        else:
            runs.append(names + [k, 1])
    return runs


#: The kinds of the jam-and-miss cases: a goal naming another part than the one held, a part
#: out of reach, a part wedged short of S. None may end located.
TRAPS = ('wrong_part', 'miss', 'jam')


@dataclass(frozen=True)
class Case:
    """
    A grasp to validate: the goal's part, the part spawned, scheme, offset a (m), kind.

    ``pinned``: the part is wedged where it lies (``part_jam``), a jam short of the stop S.
    """

    label: str
    goal: PartSpec
    spawned: PartSpec
    scheme: str
    offset: float
    kind: str
    pinned: bool = False


def random_part(rng: np.random.Generator) -> tuple[str, PartSpec]:
    """Return a custom part of the presets' families, sizes drawn inside the gripper's range."""
    family = rng.choice(['triangle', 'cylinder', 'pentagon'])
    length = float(rng.uniform(0.03, 0.045))
    if family == 'cylinder':
        radius = float(rng.uniform(0.016, 0.025))
        part = make_part('', 'cylinder', radius=radius, length=length)
        return f'cylinder R {radius * 1e3:.1f} mm', part
    if family == 'triangle':
        base, height = float(rng.uniform(0.035, 0.06)), float(rng.uniform(0.022, 0.046))
        section = [(0.0, 0.0), (base, 0.0), (base, height)]
        name = f'triangle {base * 1e3:.0f} x {height * 1e3:.0f} mm'
    else:
        scale = float(rng.uniform(0.8, 1.05))
        section = (make_part('P').section * scale).tolist()
        name = f'pentagon x {scale:.2f}'
    return name, make_part('', 'prism', length=length, section=section)


def cases(count: int = 40, seed: int = 8) -> list[Case]:
    """
    Return the validation grasps: Table I, ``count`` randomized parts, jams and misses.

    Jams and misses, three kinds (:data:`TRAPS`): 'wrong_part', a goal naming another part than
    the one in the gripper (each preset for another); 'miss', parts out of the contact link's
    reach; 'jam', parts wedged where they lie short of the stop (the ``part_jam`` fault). None
    of them may end located.
    """
    presets = {name: make_part(name) for name in ('T1', 'T2', 'C', 'P')}
    schemes = ('basic', 'joint_b_fixed')
    table = [Case(f'{name} {scheme}', part, part, scheme, 0.03, 'table')
             for name, part in presets.items() for scheme in schemes]
    rng = np.random.default_rng(seed)
    randomized = []
    for index in range(count):
        name, part = random_part(rng)
        scheme = schemes[index % 2]
        offset = float(rng.uniform(0.005, 0.06))
        randomized.append(Case(f'{name} {scheme} a {offset * 1e3:.0f} mm', part, part, scheme,
                               offset, 'random'))
    jams = []
    pairs = [('T1', 'T2'), ('T2', 'T1'), ('C', 'P'), ('P', 'C'), ('T1', 'C'), ('C', 'T2'),
             ('P', 'T2'), ('T2', 'P')]
    for goal, spawned in pairs:
        for scheme in schemes:
            jams.append(Case(f'goal {goal}, holds {spawned}, {scheme}', presets[goal],
                             presets[spawned], scheme, 0.03, 'wrong_part'))
    for name in ('T2', 'P'):
        for scheme in schemes:
            jams.append(Case(f'{name} out of reach (a 110 mm), {scheme}', presets[name],
                             presets[name], scheme, 0.11, 'miss'))
    for name, offset in (('T1', 0.03), ('T2', 0.015), ('C', 0.03), ('P', 0.045)):
        for scheme in schemes:
            jams.append(Case(f'{name} jammed at a {offset * 1e3:.0f} mm, {scheme}',
                             presets[name], presets[name], scheme, offset, 'jam', pinned=True))
    return table + randomized + jams


def summary(results: list[Comparison], kinds: list[str]) -> dict:
    """
    Return the issue's numbers over ``results`` (``kinds``: each one's case kind).

    Over Table I and the randomized parts: ``located_match``, the grasps on the model that
    succeed exactly when the grasps on the contacts do (a stopped-short or an unconfirmed end
    is not a success); of those both locate, the location times within 2 and within 10 control
    periods; ``stage_agreement``, over all the samples of the grasps on the model;
    ``arrival_within_2_ticks``: per source, of those both locate, the located onsets within 2
    control periods after the part first touched S (the simulator's truth). Over jams and
    misses: ``false_located``, grasps on the model that succeed, split into
    ``false_located_other_part_on_s`` (the goal names another part and the part held was on S
    as the grasp answered: the place is true, the part is not the goal's) and
    ``false_located_off_s`` (the part held was not on S), and by kind (:data:`TRAPS`):
    ``jams_and_misses_located`` (wedged short of S or out of reach: the issue's target, 0) and
    ``wrong_part_located`` (a goal naming another part), ``false_located_by_kind``, with
    ``wrong_part_residuals`` (the model's residuals of those) beside ``true_residual_range``
    (the residuals of the grasps located with the part truly on S). ``stage_disagreement``:
    the samples on which the sources give different stages, by 'contact stage / model stage'.
    ``model_located_short_of_full_rank``: of Table I and the randomized parts, the grasps on
    the model that succeed with the part on S but its supports short of its full rank by the
    simulator's truth (:func:`support_truth`), false by the success rule as
    ``model_located_off_s`` are; ``model_located_false``, the two together;
    ``contacts_located_short_of_full_rank``, the same of the grasps on the contacts (a check
    of the truth: the contact source locates at full rank). ``cost_ratio``: model / contacts
    per sample. ``by_scheme``: the same per scheme.
    """
    period = 1.0 / driver_settings().control_rate
    cost = {name: sum(r.cost[name] for r in results) / max(1, len(results))
            for name in ('model', 'contacts')}
    numbers = _counts(results, kinds, period)
    numbers['by_scheme'] = {
        scheme: _counts([r for r in results if r.scheme == scheme],
                        [k for r, k in zip(results, kinds) if r.scheme == scheme], period)
        for scheme in ('basic', 'joint_b_fixed')}
    numbers.update(cost_per_tick_us={k: v * 1e6 for k, v in cost.items()},
                   cost_ratio=cost['model'] / cost['contacts'] if cost['contacts'] else math.nan)
    return numbers


def _counts(results: list[Comparison], kinds: list[str], period: float) -> dict:
    """Return the counts of :func:`summary` over ``results``."""
    normal = [r for r, kind in zip(results, kinds) if kind not in TRAPS]
    jams = [r for r, kind in zip(results, kinds) if kind in TRAPS]
    located = {trap: [r for r, kind in zip(results, kinds) if kind == trap and r.success['model']]
               for trap in TRAPS}
    both = [r for r in normal if r.success['model'] and r.success['contacts']]

    def within(ticks: int) -> int:
        return sum(abs(r.location_time['model'] - r.location_time['contacts'])
                   <= ticks * period + 1e-9 for r in both)

    def arrived(source: str) -> int:
        return sum(r.arrival_lag.get(source) is not None
                   and -1e-9 <= r.arrival_lag[source] <= 2 * period + 1e-9 for r in both)
    false = [r for r in jams if r.success['model']]
    samples = sum(r.ticks for r in normal)
    # Located on S short of full rank by the truth (a result without the truth: not counted).
    short = {'model': [r for r in normal if r.success['model'] and r.truth_on_stop
                       and r.truth_full.get('model') is False],
             'contacts': [r for r in normal if r.success['contacts'] and r.truth_on_stop_contacts
                          and r.truth_full.get('contacts') is False]}

    def share(attribute: str) -> float:
        return (sum(getattr(r, attribute) * r.ticks for r in normal) / samples if samples
                else math.nan)
    return {
        'grasps': len(normal), 'jams': len(jams),
        'located_match': sum(r.success['model'] == r.success['contacts'] for r in normal),
        'contacts_located': sum(r.success['contacts'] for r in normal),
        'model_located': sum(r.success['model'] for r in normal),
        'model_located_off_s': sum(r.success['model'] and not r.truth_on_stop for r in normal),
        'model_located_short_of_full_rank': len(short['model']),
        'model_located_false': sum(r.success['model'] and not r.truth_on_stop
                                   for r in normal) + len(short['model']),
        'contacts_located_short_of_full_rank': len(short['contacts']),
        'both_located': len(both), 'time_within_2_ticks': within(2),
        'time_within_10_ticks': within(10),
        'stage_agreement': share('agreement'), 'stage_agreement_merged': share('agreement_merged'),
        'stage_disagreement': _pairs(normal),
        'arrival_within_2_ticks': {source: arrived(source) for source in ('model', 'contacts')},
        'false_located': len(false),
        'jams_and_misses': {trap: sum(kind == trap for kind in kinds) for trap in TRAPS},
        'jams_and_misses_located': len(located['jam']) + len(located['miss']),
        'wrong_part_located': len(located['wrong_part']),
        'false_located_by_kind': {trap: len(rows) for trap, rows in located.items()},
        'wrong_part_residuals': sorted(round(r.residual, 3) for r in located['wrong_part']),
        'true_residual_range': _range([r.residual for r in normal if r.success['model']
                                       and r.truth_on_stop and math.isfinite(r.residual)]),
        'false_located_other_part_on_s': sum(r.goal_other and r.truth_on_stop for r in false),
        'false_located_off_s': sum(not r.truth_on_stop for r in false),
        'jam_errors': sorted({r.error['model'] for r in jams if not r.success['model']})}


def _pairs(results: list[Comparison]) -> dict:
    """Return the samples on which the sources differ, by 'contact stage / model stage'."""
    counts: dict = {}
    for result in results:
        for contact, model, _, samples in result.stage_runs:
            key = f'{contact} / {model}'
            counts[key] = counts.get(key, 0) + samples
    return dict(sorted(counts.items(), key=lambda item: -item[1]))


def _range(values: list[float]) -> list:
    """Return [least, most] of ``values`` rounded to 1 mrad ([] for none)."""
    return [round(min(values), 3), round(max(values), 3)] if values else []


def record_trace(gripper: SimulatedGripper, goal: PartSpec, spawned: PartSpec, scheme: str,
                 offset: float, source: str = 'model', timeout: float = 3.0) -> dict:
    """
    Grasp once deciding on ``source`` and return the drive's trace (test data for the model).

    :return: {'goal': the goal's part fields, 'scheme', 'offset', 'period' (s), 'samples':
        [[time since the start s, motor angle rad, current A, limiting 0/1, joint B locked
        0/1, stop switch 0/1 or -1 without one], ...], 'contacts': the contact source's
        stages [[onset s, name], ...] (the reference, run beside it; the model reads only the
        samples and the goal), 'outcome': the grasp's error ('' located)}
    """
    samples: list[list[float]] = []
    made: list = []

    def tracked() -> Any:
        made.append(_Recorder(factory(source, compare=True, current_resolution=gripper.
                                      capabilities.current_resolution)(), samples))
        return made[-1]
    run = run_grasp(gripper, spawned, scheme, offset, timeout=timeout, locator_factory=tracked,
                    goal_part=None if same_part(goal, spawned) else goal)
    start = made[-1].start_stamp
    pair = made[-1].locator
    reference = pair.primary if source == 'contacts' else pair.shadow
    return {'goal': {'preset': goal.preset, 'shape': goal.shape, 'radius': goal.radius,
                     'length': goal.length, 'section': np.round(goal.section, 6).tolist()},
            'scheme': scheme, 'offset': offset,
            'period': 1.0 / driver_settings().control_rate,
            'samples': [[round(t - start, 6)] + row for t, *row in samples],
            'contacts': [[round(t - start, 6), stage_name(stage)]
                         for t, stage in reference.machine.history], 'outcome': run.error}


class _Recorder:
    """A contact locator that also writes down what the drive reports each sample."""

    def __init__(self, locator: Any, samples: list) -> None:
        self.locator = locator
        self.samples = samples
        self.start_stamp = 0.0

    @property
    def machine(self) -> Any:
        """Return the stage machine of the contact locator."""
        return self.locator.machine

    def start(self, stamp: float, part: 'PartSpec | None' = None) -> None:
        """Start the contact locator; remember the start."""
        self.start_stamp = stamp
        self.locator.start(stamp, part)

    def step(self, state: Any) -> Any:
        """Record the drive's reading, then follow the contacts."""
        motor = state.motor
        switch = state.stop_switch
        self.samples.append([state.stamp, round(motor.position, 6), round(motor.current, 6),
                             int(motor.limiting), int(state.joint_b_locked),
                             -1 if switch is None else int(switch)])
        return self.locator.step(state)

    def part_lost(self, state: Any) -> bool:
        """Return the judgement of the contact locator."""
        return self.locator.part_lost(state)


def calibrate(path: str) -> dict:
    """Record the free-running current of both schemes and write ``path`` (YAML); return it."""
    import yaml
    from adaptive_gripper.sim.backend import create_simulation
    gripper = create_simulation('adaptive')
    try:
        runs = {scheme: free_running_current(gripper, locked)
                for scheme, locked in (('basic', False), ('joint_b_fixed', True))}
    finally:
        gripper.close()
    with open(path) as stream:
        text = stream.read()
    head = text.split('  free_current:')[0]
    table = {scheme: [list(row) for row in run[0]] for scheme, run in runs.items()}
    start = {scheme: [list(row) for row in run[1]] for scheme, run in runs.items()}
    body = yaml.safe_dump({'free_current': table, 'free_start': start},
                          default_flow_style=None, width=95)
    with open(path, 'w') as stream:
        stream.write(head + ''.join('  ' + line + '\n' for line in body.splitlines()))
    return table


def main(argv: 'list[str] | None' = None) -> int:
    """``python -m adaptive_gripper.experiments.sensorless calibrate [FILE]``."""
    import sys
    from adaptive_gripper.files import config_path
    args = sys.argv[1:] if argv is None else argv
    if not args or args[0] != 'calibrate':
        print('usage: python -m adaptive_gripper.experiments.sensorless calibrate [FILE]')
        return 2
    path = args[1] if len(args) > 1 else str(config_path('sensorless.yaml'))
    table = calibrate(path)
    print(f'{path}: ' + ', '.join(f'{k} {len(v)} bins' for k, v in table.items()))
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
