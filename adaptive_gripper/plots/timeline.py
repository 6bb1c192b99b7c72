"""
A grasp's timeline as a picture: stage bands with the rank, motor current, position, gap to S.

Pure (matplotlib, no rclpy, no pybullet): ``simulate --plot`` feeds it the samples of an
in-process grasp, ``grasp --plot`` the ``locating_state`` and ``motor_state`` samples of a grasp
through ROS.
"""

from dataclasses import dataclass
import math
from pathlib import Path
import textwrap
from typing import Sequence

from adaptive_gripper.locating.stages import ADAPTING, LOCATED, STAGE_NAMES

#: Band colour of each stage.
STAGE_COLOURS = {0: '#dddddd', 1: '#cfe2f3', 2: '#fff2cc', 3: '#f9cb9c', 4: '#b6d7a8',
                 5: '#93c47d', 6: '#d9d2e9', 7: '#ea9999'}


@dataclass(frozen=True)
class TimelineSample:
    """
    One control sample of a grasp.

    :param time: since the grasp's start, s
    :param stage: locating stage constant
    :param rank: support-matrix rank
    :param current: motor current, A
    :param position: motor position, rad
    :param distance: estimated gap to the stop S, m (nan: unknown)
    """

    time: float
    stage: int
    rank: int
    current: float
    position: float
    distance: float


def plot_timeline(samples: Sequence[TimelineSample], path: 'str | Path', title: str = '',
                  failed: bool = False) -> Path:
    """
    Draw the timeline of a grasp into a PNG file.

    Top: the stages as coloured bands and the rank; middle: the motor current; bottom: the
    motor position and the distance to the stop. Dashed lines mark the first contact (the
    first sample at ADAPTING or beyond) and the moment the part is located; in a grasp that
    failed, the first LOCATED sample is marked as not held (the success rule wants it held).

    :param samples: the grasp's samples in time order (at least one)
    :param path: the PNG file to write
    :param title: the figure's title
    :param failed: the grasp ended without success
    :return: the path written
    :raises ValueError: no samples
    """
    if not samples:
        raise ValueError('a timeline needs at least one sample')
    from adaptive_gripper.plots import figures
    from matplotlib.patches import Patch

    times = [sample.time for sample in samples]
    figure, (top, middle, bottom) = figures.subplots(
        3, 1, sharex=True, figsize=(8, 6.5), gridspec_kw={'height_ratios': [1.2, 1, 1]})
    step = (times[-1] - times[0]) / max(1, len(times) - 1) if len(times) > 1 else 0.004
    start = 0
    seen = []
    for index in range(1, len(samples) + 1):
        if index == len(samples) or samples[index].stage != samples[start].stage:
            stage = samples[start].stage
            end = times[index] if index < len(samples) else times[-1] + step
            top.axvspan(times[start], end, color=STAGE_COLOURS.get(stage, '#ffffff'), lw=0)
            seen.append(stage)
            start = index
    top.step(times, [sample.rank for sample in samples], where='post', color='black', lw=1.2)
    top.set_ylim(-0.3, 6.5)
    top.set_yticks(range(7))
    top.set_ylabel('rank')
    top.legend(handles=[Patch(color=STAGE_COLOURS[stage], label=STAGE_NAMES[stage])
                        for stage in dict.fromkeys(seen)],
               loc='lower left', bbox_to_anchor=(0.0, 1.0), fontsize=7, ncol=8, frameon=False)
    middle.plot(times, [sample.current for sample in samples], color='tab:red', lw=1)
    middle.set_ylabel('motor current, A')
    bottom.plot(times, [sample.position for sample in samples], color='tab:blue', lw=1)
    bottom.set_ylabel('motor position, rad', color='tab:blue')
    gap = bottom.twinx()
    gap.plot(times, [sample.distance * 1e3 if math.isfinite(sample.distance) else math.nan
                     for sample in samples], color='tab:green', lw=1)
    gap.set_ylabel('distance to the stop, mm', color='tab:green')
    bottom.set_xlabel('time since the start of the grasp, s')
    for stage, label in ((ADAPTING, 'first contact'),
                         (LOCATED, 'located, not held:' if failed else 'located')):
        moment = next((sample.time for sample in samples if sample.stage >= stage
                       and sample.stage <= 5), None)
        if moment is not None:
            for axis in (top, middle, bottom):
                axis.axvline(moment, color='black', ls='--', lw=0.8)
            top.annotate(f'{label} {moment:.3f} s', (moment, 0.2), fontsize=7,
                         xytext=(3, 0), textcoords='offset points')
    if title:
        # Wrapped: a failure's message is longer than the figure is wide.
        figure.suptitle(textwrap.fill(title, 110), fontsize=9)
    figure.tight_layout()
    path = Path(path)
    figure.savefig(path, dpi=110)
    return path
