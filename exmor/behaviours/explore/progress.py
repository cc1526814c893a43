"""Knowing that a phase of the exploration makes no progress, whatever it is doing.

Each phase can get stuck its own way: seeking, the robot turns on the spot between walls it
keeps turning away from; following a wall, it is wedged in a gap the follower and the avoid
level cannot agree about; navigating, the goal and the avoid level take turns at a sharp
vertex. What they share is what the odometry shows: the robot stays on the spot — it gets
less than `min_displacement` away from where it was `window` seconds ago — or it turns on
the spot by more than `max_turn` degrees. One case odometry cannot show: pushing against
something, the wheels slip and the counters run on as if it drove. Then the readings give
it away: something is near the sensors asked about and no reading changes by even
`frozen_mm` (or `frozen_share` of it, which the sensor noise may) while the odometry runs
`blocked_travel` mm — driving, whatever is near would
come nearer or pass. Only a wall exactly parallel to the path would not, as a wall follower
holds it: following, only the front pair (10° left and right, which never see a wall
alongside) counts; driving straight on a random heading, the 45° sensors count too, but
never the 90° ones: driving straight alongside a wall by chance (with ideal sensors, room
2259) they read the same tick after tick, and the odometry was taken back 61 mm for a
push that never was (its map then scored a precision of 0.05). A 45° sensor counts only
when the 90° sensor beside it sees nothing nearer: a wall alongside shows nearer at 90°
than at 45°, and the 45° reading of a wall passed parallel by is as steady as a push's
(rooms 2253 ideal and 2237 with noise: 43 mm at 90°, 64 mm at 45°, the front clear; the
odometry taken back 62 mm for nothing, coverage 0.89 and 0.87). And
pushing into a vertex between the cones shows nothing at all to the sensors; then the
follower's odometry runs straight on with every reading as it was, farther than any wall
is long (`straight_limit`); then the robot has not moved since its heading, or a reading,
last changed. A follower along a real wall long enough, even one that holds its heading
exactly (with ideal sensors along a 1.85 m wall, room 220002 of 1851 x 1544 mm), sees the
wall's distance change by a millimetre or more every few hundred mm; counting the odometry
alone, it was taken for pushing and its odometry taken back 1.4 m. Either way
`pushed_from` says where the robot has been all the while (where the readings froze, where
the heading was last changed), and the caller may take its odometry back there.
`ProgressWatch` sees all three, tick by tick, so each phase can switch to a recovery of its
own instead of retrying the same move.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

FRONT_PAIR = (2, 3)
"""The sensors 10° left and right of straight ahead."""

BESIDE = {1: 0, 4: 5}
"""The 90° sensor beside each 45° one, on the same side."""

HELD_DEG = 1.5
"""A heading that stays within this of where it was is held exactly: pushing, the heading
does not change at all; the shipped follower along a real wall corrected it by more than
this within 380 mm on every wall of the rooms looked at (8004, 8027, 9105-9149)."""


@dataclass
class ProgressWatch:
    """Says when the robot has made no net progress (`stuck`), from its pose tick by tick."""

    min_displacement: float = 30.0  # mm: getting this far from the anchor is progress
    window: float = 20.0  # s without progress: stuck
    max_turn_deg: float = 400.0  # turning this much on the spot (near the anchor): stuck
    blocked_travel: float = 60.0  # mm of odometry with the readings frozen: pushing
    blocked_near: float = 80.0  # mm: something this near a front or 45° sensor is "near"
    frozen_mm: float = 0.5  # readings that change less than this have not changed
    frozen_share: float = 0.08  # ... nor those that change less than this share of them

    def __post_init__(self) -> None:
        self._anchor: tuple[float, float, float] | None = None  # x, y, time
        self._heading = 0.0
        self._turned = 0.0  # rad, signed, since the anchor
        self.why: str | None = None  # once stuck: in words, for the run's report
        self._frozen: tuple[tuple[float, ...], float, float, float,
                            tuple[float, float]] | None = None  # readings, x, y, mm, since
        self._straight: tuple[float, float, float, float] | None = None  # heading, x, y, mm
        self._held: tuple[float, float, float] | None = None  # heading, x, y: held since
        self._still: tuple[tuple[float, ...], float, float, float] | None = None
        # the readings as they were since x, y (the stretch's mm driven by then)
        self._jitter = Jitter()  # whether the readings are noisy
        self._held_later = False  # the heading last changed after the readings did
        self.pushed_from: tuple[float, float] | None = None  # once stuck driving straight

    def reset(self) -> None:
        """Forget the past: the phase starts afresh (a new plan, a new phase)."""
        self._anchor = None
        self._frozen = None
        self._straight = None
        self._held = None
        self._still = None
        self.why = None
        self.pushed_from = None

    def update(self, x: float, y: float, heading: float, now: float,
               readings: tuple[float, ...] | None = None,
               near_sensors: tuple[int, ...] = FRONT_PAIR,
               straight_limit: float | None = None) -> bool:
        """This tick's pose (and the eight distances, mm, of which `near_sensors` may show
        something near; and how far it may drive without turning, None: any way); True
        when the robot is stuck (and `why` says how)."""
        if readings is not None and self._pushing(x, y, readings, near_sensors):
            self.why = "pushes against something: its readings stay the same while its " \
                       "wheels turn"
            assert self._frozen is not None
            self.pushed_from = self._frozen[4]  # where the readings froze
            return True
        if straight_limit is not None and \
                self._straight_on(x, y, heading, readings) > straight_limit:
            self.why = f"drove straight on for more than {straight_limit:.0f} mm"
            assert self._held is not None
            still = self._still
            self.pushed_from = (self._held[1], self._held[2]) if still is None or \
                self._held_later else (still[1], still[2])
            return True
        if self._anchor is None:
            self._anchor, self._heading, self._turned = (x, y, now), heading, 0.0
            return False
        self._turned += math.remainder(heading - self._heading, math.tau)
        self._heading = heading
        ax, ay, since = self._anchor
        if math.hypot(x - ax, y - ay) >= self.min_displacement:
            self._anchor, self._turned = (x, y, now), 0.0
            return False
        if abs(self._turned) > math.radians(self.max_turn_deg):
            self.why = f"turned {math.degrees(abs(self._turned)):.0f}° on the spot"
            return True
        if now - since > self.window:
            self.why = (f"moved less than {self.min_displacement:g} mm in "
                        f"{now - since:.0f} s")
            return True
        return False

    def _pushing(self, x: float, y: float, readings: tuple[float, ...],
                 near_sensors: tuple[int, ...]) -> bool:
        frozen = self._frozen
        if not any(readings[k] <= self.blocked_near and readings[BESIDE.get(k, k)] >= readings[k]
                   for k in near_sensors):
            self._frozen = None
            return False
        if frozen is None or any(not self._same(a, b) for a, b in zip(frozen[0], readings)):
            self._frozen = (tuple(readings), x, y, 0.0, (x, y))
            return False
        _, fx, fy, travel, since = frozen
        travel += math.hypot(x - fx, y - fy)
        self._frozen = (frozen[0], x, y, travel, since)
        return travel >= self.blocked_travel

    def _same(self, before: float, now: float) -> bool:
        """Whether a reading has not changed: by less than `frozen_mm`, or than the share
        `frozen_share` of it — the IR noise (the twin's: +-10 % of the raw value, some 3 %
        of the distance) moves a reading by more than a fixed half millimetre, while driving
        60 mm past or towards something within 80 mm changes it by far more."""
        if before == now:
            return True
        return abs(before - now) < max(self.frozen_mm, self.frozen_share * min(before, now))

    def _straight_on(self, x: float, y: float, heading: float,
                     readings: tuple[float, ...] | None) -> float:
        """mm driven since the heading last left a 20° band either side, and (given the
        readings) since a reading last changed."""
        held = self._held
        if held is None or \
                abs(math.remainder(heading - held[0], math.tau)) > math.radians(HELD_DEG):
            self._held = (heading, x, y)
            self._held_later = True
        ref = self._straight
        if readings is not None:
            self._jitter.note(readings)
        if ref is None or abs(math.remainder(heading - ref[0], math.tau)) > math.radians(20):
            self._straight = (heading, x, y, 0.0)
            if readings is not None:  # the heading changed here too: either point
                self._still = (tuple(readings), x, y, 0.0)
            return 0.0
        travel = ref[3] + math.hypot(x - ref[1], y - ref[2])
        self._straight = (ref[0], x, y, travel)
        if readings is None:
            return travel
        still = self._still
        if still is None or not self._unchanged(still[0], readings):
            self._still = (tuple(readings), x, y, travel)
            self._held_later = False
            return 0.0
        return travel - still[3]

    def _unchanged(self, before: tuple[float, ...], now: tuple[float, ...]) -> bool:
        """Whether no reading changed: within the noise once the sensors have shown noise,
        else not at all. Ideal sensors do not jitter, and there every change is real,
        however small: a follower holding its heading exactly along a wall nearly parallel
        to it sees the wall's distance drift by 0.003 mm a mm, within the noise band
        (`_same`) for more than a metre."""
        if not self._jitter.seen:
            return tuple(before) == tuple(now)
        floor, share = self.frozen_mm, self.frozen_share  # `_same`, written out: every tick
        for a, b in zip(before, now):
            if a != b and abs(a - b) >= max(floor, share * min(a, b)):
                return False
        return True


class Jitter:
    """Whether the sensors are noisy: a reading has moved up and then down again, or down
    and up, from one tick to the next (`seen`; it stays so)."""

    __slots__ = ("seen", "_last", "_ways")

    def __init__(self) -> None:
        self.seen = False
        self._last: tuple[float, ...] | None = None
        self._ways: list[int] = []  # the way each reading last moved: +1, -1 or 0

    def note(self, readings: tuple[float, ...]) -> None:
        last, self._last = self._last, tuple(readings)
        if self.seen:
            return
        if last is None or len(last) != len(readings):
            self._ways = [0] * len(readings)
            return
        ways = self._ways
        for k, (before, now) in enumerate(zip(last, readings)):
            if now != before:
                way = 1 if now > before else -1
                if ways[k] == -way:
                    self.seen = True
                ways[k] = way
