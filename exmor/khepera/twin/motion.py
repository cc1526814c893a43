"""Differential drive for the twin: two wheels (wheels.py), wheel noise, the body, collisions.

Physics runs on a fixed 10 ms tick on a global grid (tick k covers [k*0.01, (k+1)*0.01) s),
like the robot's own 100 Hz motor controller: each wheel's speed is decided when a tick is
entered and held through it (a `D` command changes it at once), so within a tick both
wheels turn at constant speed and the body moves on an exact circular arc. Splitting a tick
into pieces therefore changes nothing but rounding.

The encoders count the wheel's commanded rotation; the body moves by the noisy wheel
travel. That gap is the odometry drift that the paper names as the main limit of its maps.
"""

from __future__ import annotations

import math

import numpy as np

from exmor.body import Body
from exmor.geometry import LocalView, Scene, arc_end
from exmor.geometry.frames import SINC_SERIES_BELOW
from exmor.khepera.twin.wheels import SPEED_MODE, TICK_S, WheelController, round_half_up
from exmor.units import KHEPERA_I_UNITS, WheelUnits

MAX_SUBSTEP_MM = 2.0
"""Longest translation checked in one piece: far below the body's radius, so no tunnelling."""

LONGEST_STEP_MM = 8.0
"""Longer moves in one call (very fast wheels, large noise) are split into steps this long."""

LOCAL_SLACK_MM = 20.0
LOCAL_TRUST_MM = 60.0
"""Collision checks look only at shapes near the body (see geometry.LocalView): those
within TRUST + SLACK mm, refreshed after the body moved SLACK mm. TRUST exceeds the body's
radius plus the longest step, so no contact can be missed."""

_REFINE_SAMPLES = 32
"""Fractions tried at once when narrowing down the point of contact."""

CONTACT_TOLERANCE_MM = 0.01
"""A blocked body stops within this distance of the contact point."""

_NORMAL_STEP_MM = 0.05
"""Half the step over which the clearance's slope gives a contact's surface normal."""

SLIDE_LIFT = 0.01
"""A slide whose tangent is blocked at once is tried again turned this share of its length
away from the surface (0.6°): enough to clear the finite difference's error, far too
little to show in a path. Without it a body could hang on the end of a polygon's edge for
good, its wheels turning (room 11010)."""

CONTACT_GAP_TICKS = 10
"""Two blocked ticks at most this many ticks apart (0.1 s) belong to one contact: a body
pushing or scraping along a wall is blocked in most ticks, not all, and a contact counted
per control cycle would grow with the cycle's rate (an e-puck's 8 ms against a Khepera's
100 ms at 9600 baud)."""

_BOUNDARY_TOLERANCE_TICKS = 1e-9
_NOISE_BATCH_TICKS = 256

class DifferentialDrive:
    """The robot's motors and body in one arena: commands in, counters and true pose out."""

    def __init__(self, body: Body, scene: Scene, pose: tuple[float, float, float], *,
                 rng: np.random.Generator | None = None, wheel_noise: float = 0.0,
                 units: WheelUnits = KHEPERA_I_UNITS) -> None:
        if wheel_noise < 0:
            raise ValueError(f"wheel_noise must be >= 0, got {wheel_noise}")
        if wheel_noise > 0 and rng is None:
            raise ValueError("wheel noise needs a random generator")
        self.body = body
        self.scene = scene
        self._view = LocalView(scene, reach=LOCAL_TRUST_MM + LOCAL_SLACK_MM,
                               slack=LOCAL_SLACK_MM)
        self.units = units
        self._speed_unit = units.speed_unit_mm_s  # mm/s per speed unit
        self.wheels = (WheelController(units=units), WheelController(units=units))
        self.collisions = 0  # ticks in which the body was blocked
        self.contacts = 0  # runs of blocked ticks, gaps of CONTACT_GAP_TICKS merged
        self.in_contact = False
        self._rng = rng
        self._noise = float(wheel_noise)
        self._factors = (1.0, 1.0)
        # Factors drawn ahead, per wheel, the next at the end (floats: lists of pairs would
        # hand the garbage collector hundreds of objects a batch).
        self._pending_left: list[float] = []
        self._pending_right: list[float] = []
        self._time = 0.0
        self._tick = 0  # index of the tick that `_offset` lies in
        self._offset = 0.0  # seconds into that tick
        self._entered = False  # its start-of-tick work (noise, profile) is done
        self._last_blocked_tick = -1
        self._margin = -math.inf  # free distance the centre may still travel unchecked
        self.place(*pose)

    # --- time ---------------------------------------------------------------------------

    @property
    def time(self) -> float:
        return self._time

    def advance_to(self, t: float) -> None:
        """Integrate whole ticks and a final partial tick up to time t (s)."""
        if not math.isfinite(t):
            raise ValueError(f"time must be a finite number of seconds, got {t}")
        if t < self._time:
            raise ValueError(f"cannot go back in time: at {self._time} s, asked for {t} s")
        q = t / TICK_S
        nearest = round(q)
        if abs(q - nearest) < _BOUNDARY_TOLERANCE_TICKS:
            end_tick, end_offset = int(nearest), 0.0
        else:
            end_tick, end_offset = math.floor(q), t - math.floor(q) * TICK_S
        left, right = self.wheels
        if left.mode == SPEED_MODE and right.mode == SPEED_MODE:
            self._run_speed_mode(end_tick, end_offset)
        else:
            while self._tick < end_tick:
                self._run_until(TICK_S)
                self._finish_tick()
            if end_offset > self._offset:
                self._run_until(end_offset)
        self._time = float(t)

    def _run_speed_mode(self, end_tick: int, end_offset: float) -> None:
        """`advance_to` with both wheels in speed mode, the common case, in few calls.

        It does what the general path (`_run_until`, `_enter_tick`, `_move_body`) does,
        with the same floating-point operations in the same order, so the numbers are the
        same bit for bit; only moves that need a collision check (or splitting) go the
        general way. The state lives in local variables through the loop and goes back to
        the object at its end (and around a checked move, which reads and writes it).
        """
        left, right = self.wheels
        # In speed mode a wheel turns at its commanded speed from the moment it is set.
        left.speed, left._arrives = left.commanded_speed, False
        right.speed, right._arrives = right.commanded_speed, False
        speed_left, speed_right = left.speed, right.speed
        # Encoder pulses per tick: the speeds themselves on a Khepera (a factor of 1.0).
        step_left = speed_left * left.pulses_per_tick
        step_right = speed_right * right.pulses_per_tick
        position_left, position_right = left.position, right.position
        unit, base, noisy = self._speed_unit, self.body.wheel_base, self._noise > 0
        pending_left, pending_right = self._pending_left, self._pending_right
        tick, at, entered = self._tick, self._offset, self._entered
        factor_left, factor_right = self._factors
        x, y, heading, margin, contact = (self._x, self._y, self._heading, self._margin,
                                          self.in_contact)
        sin, cos = math.sin, math.cos
        while True:
            whole = tick < end_tick
            if not whole and not end_offset > at:
                break
            if not entered:
                if noisy:
                    if not pending_left:
                        self._draw_factors()
                    factor_left, factor_right = pending_left.pop(), pending_right.pop()
                entered = True
            offset = TICK_S if whole else end_offset
            duration = offset - at
            if duration > 0:
                ticks = duration / TICK_S
                position_left += step_left * ticks
                position_right += step_right * ticks
                v_left = speed_left * factor_left * unit
                v_right = speed_right * factor_right * unit
                v = (v_left + v_right) / 2.0
                turn = (v_right - v_left) / base * duration
                path = abs(v) * duration
                if path == 0.0:
                    heading += turn
                    contact = False
                elif path <= margin and path <= LONGEST_STEP_MM:
                    # arc_end's scalar case written out (the same operations: the call
                    # cost a third of this loop)
                    half = turn / 2.0
                    chord = v * duration * (1.0 - half * half / 6.0
                                            if abs(half) < SINC_SERIES_BELOW
                                            else sin(half) / half)
                    angle = heading + half
                    x, y, heading = x + chord * cos(angle), y + chord * sin(angle), heading + turn
                    margin -= path
                    contact = False
                else:
                    self._x, self._y, self._heading, self._margin = x, y, heading, margin
                    self._tick, self._factors = tick, (factor_left, factor_right)
                    self._move_body(duration)
                    x, y, heading, margin, contact = (self._x, self._y, self._heading,
                                                      self._margin, self.in_contact)
            at = offset
            if whole:
                tick += 1  # _finish_tick: in speed mode no wheel ends on a target
                at = 0.0
                entered = False
        left.position, right.position = position_left, position_right
        self._tick, self._offset, self._entered = tick, at, entered
        self._factors = (factor_left, factor_right)
        self._x, self._y, self._heading, self._margin = x, y, heading, margin
        self.in_contact = contact

    def _run_until(self, offset: float) -> None:
        if not self._entered:
            self._enter_tick()
        duration = offset - self._offset
        if duration > 0:
            for wheel in self.wheels:
                wheel.run(duration / TICK_S)
            self._move_body(duration)
        self._offset = offset

    def _enter_tick(self) -> None:
        if self._noise > 0:
            if not self._pending_left:
                self._draw_factors()
            self._factors = (self._pending_left.pop(), self._pending_right.pop())
        for wheel in self.wheels:
            wheel.start_tick()
        self._entered = True

    def _draw_factors(self) -> None:
        """Wheel factors for many ticks at once (numpy calls cost more than the numbers);
        the stream of factors per tick is the same for a seed either way. Refills the
        lists in place (a tick loop holds them)."""
        sd = self._noise
        draws = np.clip(self._rng.normal(0.0, sd, (_NOISE_BATCH_TICKS, 2)),
                        -3 * sd, 3 * sd) + 1.0
        self._pending_left.extend(draws[::-1, 0].tolist())
        self._pending_right.extend(draws[::-1, 1].tolist())

    def _finish_tick(self) -> None:
        for wheel in self.wheels:
            wheel.end_tick()
        self._tick += 1
        self._offset = 0.0
        self._entered = False

    # --- commands -----------------------------------------------------------------------

    def set_speed(self, left: int, right: int) -> None:
        self.wheels[0].set_speed(left)
        self.wheels[1].set_speed(right)

    def set_position_target(self, left: int, right: int) -> None:
        self.wheels[0].set_target(left)
        self.wheels[1].set_target(right)

    def set_profile(self, max_left: int, acc_left: int, max_right: int, acc_right: int) -> None:
        self.wheels[0].set_profile(max_left, acc_left)
        self.wheels[1].set_profile(max_right, acc_right)

    def set_counters(self, left: int, right: int) -> None:
        self.wheels[0].set_position(left)
        self.wheels[1].set_position(right)

    def counters(self) -> tuple[int, int]:
        # round_half_up, written out: every H reads them
        left, right = self.wheels
        return math.floor(left.position + 0.5), math.floor(right.position + 0.5)

    def speeds(self) -> tuple[int, int]:
        return tuple(round_half_up(w.speed) for w in self.wheels)  # type: ignore[return-value]

    def motion_status(self) -> tuple[int, int, int, int, int, int]:
        left, right = self.wheels
        return (int(left.on_target), left.mode, left.error,
                int(right.on_target), right.mode, right.error)

    # --- body ---------------------------------------------------------------------------

    @property
    def pose(self) -> tuple[float, float, float]:
        """True pose: x mm, y mm, heading rad in (-pi, pi]."""
        heading = math.remainder(self._heading, 2 * math.pi)
        return self._x, self._y, heading

    def place(self, x: float, y: float, heading: float) -> None:
        """Teleport the body (heading in radians); ValueError if it would overlap."""
        dist, _ = self.scene.clearance(x, y)
        dist = np.minimum(dist, self._view.trusted)
        if dist[0] < self.body.radius:
            raise ValueError(f"a body of radius {self.body.radius} mm at ({x}, {y}) "
                             "overlaps an obstacle or leaves the arena")
        self._x, self._y, self._heading = float(x), float(y), float(heading)
        self._margin = float(dist[0]) - self.body.radius
        self.in_contact = False

    def _move_body(self, duration: float) -> None:
        left = self.wheels[0].speed * self._factors[0] * self._speed_unit
        right = self.wheels[1].speed * self._factors[1] * self._speed_unit
        v = (left + right) / 2.0
        turn = (right - left) / self.body.wheel_base * duration  # heading change, rad
        path = abs(v) * duration  # arc length: no point of the arc is farther than this
        if path == 0.0:
            self._heading += turn
            self.in_contact = False
            return
        if path > LONGEST_STEP_MM:
            # Speeds are constant, so n shorter arcs make up the same arc exactly; each
            # then stays well inside the part of the scene that the local view trusts.
            pieces = math.ceil(path / LONGEST_STEP_MM)
            for _ in range(pieces):
                self._move_body(duration / pieces)
            return
        if path > self._margin:
            # The local view knows, once per rebuild, how far the nearest solid is at
            # least: far from everything that clears the move without sampling its arc.
            self._margin = max(self._margin,
                               self._view.free_distance(self._x, self._y) - self.body.radius)
        if path <= self._margin:
            self._x, self._y, self._heading = arc_end(self._x, self._y, self._heading,
                                                      v * duration, turn)
            self._margin -= path
            self.in_contact = False
            return
        self._move_checked(v * duration, turn, path)

    def _clearance(self, xs: np.ndarray, ys: np.ndarray, spread: float) -> np.ndarray:
        """Clearance of points within `spread` mm of the body, capped where the local view
        stops being exact (so the free margin is never overestimated).

        Outline distance is enough: every point checked lies within MAX_SUBSTEP_MM (far
        less than the radius) of a point already known to be free.
        """
        local = self._view.around(self._x, self._y)
        return np.minimum(local.outline_distance(xs, ys), self._view.trusted - spread)

    def _arc_points(self, distance: float, turn: float, fractions: np.ndarray
                    ) -> tuple[np.ndarray, np.ndarray]:
        """Positions after `fractions` of an arc of signed length `distance` turning `turn`."""
        xs, ys, _ = arc_end(self._x, self._y, self._heading, distance * fractions,
                            turn * fractions)
        return xs, ys

    def _free_fraction(self, points, path: float) -> tuple[float, float | None]:
        """How far along a move (as a fraction) the body stays free, and its clearance there.

        `points(fractions)` gives the centre's positions along the move. The first try
        looks at the ends of all pieces and 32 points inside the first one (where a body
        already touching a wall meets it); each further try narrows the blocked interval
        32-fold, until it is below CONTACT_TOLERANCE_MM.
        """
        radius = self.body.radius
        pieces = max(1, math.ceil(path / MAX_SUBSTEP_MM))
        steps = np.arange(1, _REFINE_SAMPLES + 1) / _REFINE_SAMPLES
        fractions = np.concatenate([steps / pieces, np.arange(2, pieces + 1) / pieces])
        lo, free_clearance = 0.0, None
        while True:
            xs, ys = points(fractions)
            clear = self._clearance(xs, ys, path)
            blocked = clear < radius
            if not blocked.any():
                return float(fractions[-1]), float(clear[-1])
            first = int(np.argmax(blocked))
            if first > 0:
                lo, free_clearance = float(fractions[first - 1]), float(clear[first - 1])
            hi = float(fractions[first])
            if (hi - lo) * path <= CONTACT_TOLERANCE_MM:
                return lo, free_clearance
            fractions = lo + (hi - lo) * steps

    def _move_checked(self, distance: float, turn: float, path: float) -> None:
        """Move along the arc in checked pieces; on contact, slide along the surface.

        The body is round and smooth: what is left of the move after the contact keeps its
        part along the surface (the wheels slip sideways) and loses the part into it. Head
        on, nothing is left and the body stops; at a shallow angle, or against a vertex it
        meets off centre, it scrapes along or round it as a real Khepera does.
        """
        lo, free_clearance = self._free_fraction(
            lambda f: self._arc_points(distance, turn, f), path)
        contact = lo < 1.0
        if lo > 0.0:
            xs, ys = self._arc_points(distance, turn, np.array([lo]))
            self._x, self._y = float(xs[0]), float(ys[0])
        if contact:
            free_clearance = self._slide((1.0 - lo) * distance, self._heading + turn * (1.0 + lo) / 2.0,
                                         free_clearance)
        self._heading += turn  # the body is round: turning on the spot is always free
        # Without a fresh clearance, 0 is a safe margin: the next move gets checked.
        self._margin = 0.0 if free_clearance is None else free_clearance - self.body.radius
        self.in_contact = contact
        if contact and self._last_blocked_tick != self._tick:
            last = self._last_blocked_tick
            if last < 0 or self._tick - last > CONTACT_GAP_TICKS:
                self.contacts += 1
            self._last_blocked_tick = self._tick
            self.collisions += 1

    def _slide(self, left: float, direction: float, free_clearance: float | None
               ) -> float | None:
        """Move the part of a blocked move of `left` mm along `direction` that runs along
        the surface in contact; return the clearance where the body then is."""
        normal = self._surface_normal()
        if normal is None:
            return free_clearance
        dx, dy = left * math.cos(direction), left * math.sin(direction)
        into = dx * normal[0] + dy * normal[1]
        if into >= 0.0:
            return free_clearance
        tx, ty = dx - into * normal[0], dy - into * normal[1]
        length = math.hypot(tx, ty)
        if length <= CONTACT_TOLERANCE_MM:
            return free_clearance
        x0, y0 = self._x, self._y
        lo, clearance = self._free_fraction(lambda f: (x0 + tx * f, y0 + ty * f), length)
        if lo <= 0.0:
            # Where an edge ends in a vertex the normal (a finite difference) is off by a
            # hair and the tangent grazes nanometres into the outline: lift it off a little.
            lx, ly = tx + SLIDE_LIFT * length * normal[0], ty + SLIDE_LIFT * length * normal[1]
            lo, clearance = self._free_fraction(lambda f: (x0 + lx * f, y0 + ly * f), length)
            if lo <= 0.0:
                return free_clearance
            tx, ty = lx, ly
        self._x, self._y = x0 + tx * lo, y0 + ty * lo
        return clearance

    def _surface_normal(self) -> tuple[float, float] | None:
        """Unit vector from the surface the body touches towards its centre (the gradient
        of the centre's clearance), or None where the clearance has no clear slope."""
        e = _NORMAL_STEP_MM
        xs = np.array([self._x + e, self._x - e, self._x, self._x])
        ys = np.array([self._y, self._y, self._y + e, self._y - e])
        d = self._view.around(self._x, self._y).outline_distance(xs, ys)
        gx, gy = float(d[0] - d[1]), float(d[2] - d[3])
        norm = math.hypot(gx, gy)
        if norm < 1e-3 * e:
            return None
        return gx / norm, gy / norm
