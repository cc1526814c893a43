"""The stall detector keeps its counts as samples come and go; its verdicts are those of a
count made afresh over the window, whatever the sequence of levels and rules."""

from __future__ import annotations

import math
import random
from collections import Counter

import pytest

from exmor.behaviours.command import STOP, MotionCommand
from exmor.behaviours.percept import Goal, Pose
from exmor.behaviours.stall import DITHER, NO_PROGRESS, Sample, StallDetector


def verdict_afresh(detector: StallDetector):
    """The verdict on the detector's window, everything counted anew (as it was before
    the counts were kept)."""
    s, window = detector.settings, list(detector._window)
    moving = sum(x.command.v != 0 or x.command.phi != 0 for x in window)
    if moving < s.moving_share * len(window):
        return None
    first = window[0]
    target = first.target if all(x.target == first.target for x in window) else None
    if target is not None:
        rho0 = math.hypot(target.x - first.pose.x, target.y - first.pose.y)
        progress = rho0 - min(math.hypot(target.x - x.pose.x, target.y - x.pose.y)
                              for x in window)
    else:  # how far it ever got from where the window began
        progress = max(math.hypot(x.pose.x - first.pose.x, x.pose.y - first.pose.y)
                       for x in window)
    if progress >= s.progress:
        return None
    keys = [(x.level, x.fired) for x in window]
    counts = Counter(keys).most_common(2)
    pairs = tuple(key for key, _ in counts)
    if len(counts) == 2 and counts[0][1] + counts[1][1] >= s.pair_share * len(keys):
        a, b = pairs
        switches = sum(1 for k0, k1 in zip(keys, keys[1:]) if k0 != k1 and {k0, k1} == {a, b})
        if switches >= s.switches:
            return DITHER, pairs
    return NO_PROGRESS, pairs


@pytest.mark.parametrize("seed", range(8))
def test_kept_counts_give_the_verdict_of_counts_made_afresh(seed):
    rng = random.Random(seed)
    detector = StallDetector()
    keys = [("avoid", "rule 1"), ("avoid", "rule 2"), ("goal", "rule 1"), ("goal", None),
            (None, None)][:rng.randint(2, 5)]
    goal = Goal(300.0, 0.0) if seed % 2 else None
    x = y = t = 0.0
    checked = dithers = stalls = 0
    for _ in range(3000):
        t += 0.06
        if rng.random() < (0.3 if int(t / 75.0) % 2 else 0.01):  # stretches of moving
            x, y = x + rng.uniform(-8, 8), y + rng.uniform(-8, 8)
        mode = int(t / 25.0) % 3  # stretches of alternation, of one rule, of anything
        if mode == 0:
            level, fired = keys[int(t * 3) % 2]
        elif mode == 1:  # one rule, then another: few switches
            level, fired = keys[int(t / 6.0) % 2]
        else:
            level, fired = rng.choice(keys)
        command = STOP if rng.random() < 0.05 else MotionCommand(40.0, 0.0)
        sample = Sample(t, Pose(x, y, 0.0), command, level, fired, goal)
        detector.observe(sample)
        if detector._window and t - detector._window[0].time >= detector.settings.window:
            expected = verdict_afresh(detector)
            assert detector._verdict() == expected
            checked += 1
            dithers += expected is not None and expected[0] == DITHER
            stalls += expected is not None
    # long windows were compared, with stalls of both kinds among them
    assert checked > 1000 and 0 < dithers < stalls < checked
