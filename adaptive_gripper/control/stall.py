"""
The one stall rule: the motor pushes at its current limit and its position does not progress.

An instantaneous speed threshold is fooled by chatter: a motor held against an end stop or a
clamped part oscillates by a few hundredths of a rad/s and never counts as still. The rule here
judges the progress of the motor position over a window instead.
"""

from collections import deque
import math
from typing import Any


class StallDetector:
    """
    Stalled: current at the limit for ``window`` s while the motor turned less than ``distance``.

    :param window: s the condition must hold (the stall window)
    :param speed: the motor counts as not progressing below this mean speed, rad/s: the largest
        position range within the window is ``speed * window`` rad
    """

    def __init__(self, window: float, speed: float) -> None:
        """Create a detector that has seen nothing."""
        if not (math.isfinite(window) and window > 0 and math.isfinite(speed) and speed > 0):
            raise ValueError(f'stall window and speed must be positive, got {window}, {speed}')
        self.window = float(window)
        self.distance = float(speed) * float(window)
        self._samples: deque = deque()
        self.stalled = False

    def reset(self) -> None:
        """Forget the samples (a new grasp, a new command)."""
        self._samples.clear()
        self.stalled = False

    def update(self, stamp: float, motor: Any) -> bool:
        """
        Feed one motor reading; return whether the motor is stalled now.

        :param stamp: time of the reading, s
        :param motor: a reading with ``limiting`` (bool) and ``position`` (rad)
        """
        samples = self._samples
        if not motor.limiting:
            samples.clear()
            self.stalled = False
            return False
        samples.append((stamp, float(motor.position)))
        # Keep one sample at or before the window's start: it bounds the window.
        start = stamp - self.window + 1e-9
        while len(samples) > 1 and samples[1][0] <= start:
            samples.popleft()
        positions = [position for _, position in samples]
        self.stalled = (samples[0][0] <= start
                        and max(positions) - min(positions) < self.distance)
        return self.stalled
