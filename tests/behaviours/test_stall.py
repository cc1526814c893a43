"""The stall detector on hand-made tick sequences, and the escape's parts on their own."""

from __future__ import annotations

import math

from exmor.behaviours.command import STOP, MotionCommand
from exmor.behaviours.controllers import ControlOutput
from exmor.behaviours.escape import MirroredController, OutlineEscape
from exmor.behaviours.percept import Goal, Percept, Pose
from exmor.behaviours.stall import DITHER, NO_PROGRESS, Sample, StallDetector

DT = 0.06  # s, about one tick at 9600 baud
GOAL = Goal(300.0, -400.0)
PUSH = MotionCommand(40.0, 90.0)  # what avoid rule 2 commands
TURN_LEFT = MotionCommand(0.0, -90.0)  # what goal rule 2 commands


def vertex_push(seconds: float, *, start: float = 0.0):
    """The issue's vertex case as the session sees it: avoid rule 2 and goal rule 2 take
    turns every few ticks while the odometry runs away from the goal at 20 mm/s (the wheels
    slip) along the heading."""
    ticks = round(seconds / DT)
    for i in range(ticks):
        t = start + i * DT
        avoid = (i // 4) % 2 == 0
        pose = Pose(-20.0 * t * 0.5, 20.0 * t * 0.8, math.radians(120))
        yield Sample(t, pose, PUSH if avoid else TURN_LEFT, "avoid" if avoid else "goal",
                     "2", GOAL)


def feed(detector, samples):
    return [stall for sample in samples if (stall := detector.observe(sample)) is not None]


def test_two_levels_taking_turns_without_getting_nearer_the_goal_is_a_dither_stall():
    detector = StallDetector()
    started = feed(detector, vertex_push(30.0))
    assert len(started) == 1, "a stall is reported once, however long it lasts"
    stall = started[0]
    assert stall.kind == DITHER
    assert set(stall.pairs) == {("avoid", "2"), ("goal", "2")}
    assert 9.5 <= stall.detected <= 10.5 and stall.start < 0.1
    assert stall.ongoing and detector.current is stall
    detector.finish(30.0)
    assert not stall.ongoing and 29 <= stall.duration() <= 30.1
    stall.where = "the triangle (obstacle[2])"
    text = stall.describe()
    assert text.startswith("stuck at the triangle (obstacle[2]) for 30 s: ")
    assert "avoid rule 2" in text and "goal rule 2" in text and text.endswith("alternate")
    data = stall.to_json()
    assert data["kind"] == "dither" and data["where"] == "the triangle (obstacle[2])"
    assert {"level": "avoid", "rule": "2"} in data["levels"] and data["end"] == 30.0


def test_the_same_alternation_while_getting_nearer_the_goal_is_no_stall():
    detector = StallDetector()
    samples = []
    for s in vertex_push(30.0):
        k = s.time / 30.0  # 300 mm nearer the goal in 30 s: slow, but progress
        samples.append(Sample(s.time, Pose(GOAL.x * k, GOAL.y * k * 0.5 + GOAL.y * k * 0.5),
                              s.command, s.level, s.fired, GOAL))
    assert feed(detector, samples) == [] and detector.stalls == []


def test_turning_on_the_spot_for_a_whole_window_is_no_progress():
    detector = StallDetector()
    samples = [Sample(i * DT, Pose(0.0, 0.0, i * 0.1), MotionCommand(0.0, 90.0), "forward",
                      None) for i in range(300)]
    started = feed(detector, samples)
    assert [s.kind for s in started] == [NO_PROGRESS]
    assert started[0].pairs == (("forward", None),)
    assert "forward drove, no progress" in started[0].describe()


def test_standing_still_on_purpose_is_no_stall():
    detector = StallDetector()
    samples = [Sample(i * DT, Pose(), STOP, "goal", "21") for i in range(400)]
    assert feed(detector, samples) == []


def test_driving_away_is_progress_without_a_goal():
    detector = StallDetector()
    samples = [Sample(i * DT, Pose(i * DT * 40.0, 0.0), MotionCommand(40.0, 0.0), "forward",
                      None) for i in range(400)]
    assert feed(detector, samples) == []


def test_going_out_and_back_within_the_window_is_progress_without_a_goal():
    # `one_obstacle`, noise seed 0: the lap of the outer wall ended near the start, the
    # robot drove 160 mm out to the box and came back along it, 23 mm from where it was
    # 10 s before; the window was reported "stuck at the box for 10 s"
    detector = StallDetector()
    out_and_back = [Sample(i * DT, Pose(80.0 - abs(80.0 - i * DT * 16.0), 0.0),
                           MotionCommand(40.0, 0.0), "explore", "circle: 5")
                    for i in range(168)]  # 10 s: 80 mm out, 80 mm back
    assert feed(detector, out_and_back) == []
    rocking = [Sample(i * DT, Pose(10.0 - abs(10.0 - i * DT * 2.0), 0.0),
                      MotionCommand(40.0, 0.0), "explore", "circle: 5") for i in range(200)]
    assert [stall.kind for stall in feed(StallDetector(), rocking)] == [NO_PROGRESS]


def test_a_stall_ends_when_the_robot_gets_going_and_a_new_one_is_a_new_record():
    detector = StallDetector()
    samples = list(vertex_push(15.0))
    last = samples[-1].pose
    t0 = samples[-1].time
    # then 10 s straight to the goal, 30 mm/s, then stuck again
    dx, dy = GOAL.x - last.x, GOAL.y - last.y
    length = math.hypot(dx, dy)
    for i in range(1, round(10.0 / DT)):
        k = 30.0 * i * DT / length
        samples.append(Sample(t0 + i * DT, Pose(last.x + dx * k, last.y + dy * k),
                              MotionCommand(30.0, 0.0), "goal", "5", GOAL))
    samples += list(vertex_push(15.0, start=samples[-1].time + DT))
    started = feed(detector, samples)
    assert len(started) == 2 and all(s.kind == DITHER for s in started)
    first, second = started
    assert first.end is not None and first.end < second.start
    assert 12 <= first.duration() <= 17.5  # it ended within `resume` s of 15 s


def percept(t, distances, pose=Pose(), command=STOP, goal=GOAL):
    return Percept(t, (0,) * 8, (0,) * 8, distances, pose, command, goal)


class AlwaysLeft:
    """A follower that always steers left (towards a wall on its left), and says so."""

    name = "left"
    reads = frozenset({"ir0"})

    def decide(self, inputs):
        return ControlOutput(MotionCommand(40.0, -30.0), "5", ("5",))


def test_a_mirrored_controller_sees_left_as_right_and_turns_the_other_way():
    seen = {}

    class Spy:
        name, reads = "spy", frozenset()

        def decide(self, inputs):
            seen.update(inputs)
            return ControlOutput(MotionCommand(40.0, -30.0), "5", ())

    out = MirroredController(Spy()).decide({**{f"ir{i}": float(i) for i in range(8)},
                                             "phi": 10.0, "alpha": 20.0})
    assert [seen[f"ir{i}"] for i in range(8)] == [5.0, 4.0, 3.0, 2.0, 1.0, 0.0, 7.0, 6.0]
    assert seen["phi"] == -10.0 and seen["alpha"] == -20.0
    assert out.command == MotionCommand(40.0, 30.0) and out.fired == "5"


def test_the_escape_starts_at_an_obstacle_without_progress_and_keeps_the_obstacle_on_its_side():
    escape = OutlineEscape(AlwaysLeft())
    right_wall = (math.inf,) * 4 + (40.0, 35.0, math.inf, math.inf)  # nothing ahead
    for i in range(100):  # 6 s at the same place, something on the right
        out = escape.propose(percept(i * DT, right_wall), 500.0, 30.0)
        if escape.active is None:
            assert out is None and i * DT < escape.settings.trigger + DT
    episode = escape.active
    assert episode is not None and episode.side == "right"
    assert out.command == MotionCommand(40.0, 30.0)  # the left follower, mirrored
    assert out.fired == "escape right 5"


def test_the_escape_does_not_start_in_the_open_and_not_when_switched_off():
    nothing = (math.inf,) * 8
    escape = OutlineEscape(AlwaysLeft())
    assert all(escape.propose(percept(i * DT, nothing), 500.0, 30.0) is None
               for i in range(200))
    off = OutlineEscape(AlwaysLeft(), enabled=False)
    wall = (40.0,) * 3 + (math.inf,) * 5
    assert all(off.propose(percept(i * DT, wall), 500.0, 30.0) is None for i in range(200))
    assert off.episodes == []


BESIDE_RIGHT = (math.inf,) * 5 + (25.0, math.inf, math.inf)  # only the right 90° sensor


def started_after(escape, rho, *, step_mm=0.0, seconds=8.0):
    """When an escape began at a wall beside the robot with the goal 3° to the right (in
    nobody's way), the robot moving `step_mm` a tick; None when none began."""
    for i in range(round(seconds / DT)):
        escape.propose(percept(i * DT, BESIDE_RIGHT, Pose(i * step_mm, 0)), rho, 3.0)
        if escape.active is not None:
            return i * DT
    return None


def test_a_wall_beside_the_way_starts_an_escape_only_when_the_robot_stays_on_one_spot():
    assert started_after(OutlineEscape(AlwaysLeft()), 500.0, step_mm=2.0) is None  # moving
    began = started_after(OutlineEscape(AlwaysLeft()), 500.0)  # turning on the spot
    assert began is not None and 4.0 <= began < 4.0 + 2 * DT


def test_near_the_goal_an_escape_starts_on_one_spot_but_not_where_the_robot_settles():
    escape = OutlineEscape(AlwaysLeft())
    assert started_after(escape, 60.0) is not None  # within home (70 mm), stuck
    assert escape.active.side == "right"
    assert started_after(OutlineEscape(AlwaysLeft()), 60.0, step_mm=2.0) is None
    assert started_after(OutlineEscape(AlwaysLeft()), 9.0) is None  # settling at the goal


def test_an_escape_begun_near_the_goal_leaves_once_off_the_spot_with_the_goal_free():
    escape = OutlineEscape(AlwaysLeft())
    t = started_after(escape, 60.0)
    episode = escape.active
    for k in range(1, 7):  # 5 mm a tick along the outline, the goal no nearer
        out = escape.propose(percept(t + k * DT, BESIDE_RIGHT, Pose(5.0 * k, 0)), 60.0, 3.0)
        assert (out is None) == (k * 5.0 >= 30.0), k
    assert episode.outcome == "left the outline" and episode.length == 30.0


def test_the_escape_leaves_the_outline_nearer_the_goal_with_the_goal_direction_free():
    escape = OutlineEscape(AlwaysLeft())
    wall_left = (40.0, 50.0) + (math.inf,) * 6
    t = 0.0
    while escape.active is None:
        escape.propose(percept(t, wall_left), 500.0, -90.0)
        t += DT
    episode = escape.active
    assert episode.side == "left" and episode.rho_start == 500.0
    # nearer, but the goal lies to the left, behind the obstacle: go on following
    assert escape.propose(percept(t, wall_left, Pose(10, 0)), 450.0, -90.0) is not None
    # nearer and the goal ahead-right, where nothing is seen: leave
    assert escape.propose(percept(t + DT, wall_left, Pose(20, 0)), 440.0, 60.0) is None
    assert escape.active is None and episode.outcome == "left the outline"
    assert episode.rho_end == 440.0


WALL_LEFT = (40.0, 50.0) + (math.inf,) * 6


def escaping(escape, distances, t=0.0, rho=500.0, alpha=-90.0, pose=Pose(), goal=GOAL):
    """Feed the same percept until an escape begins; the time it began."""
    while escape.active is None:
        escape.propose(percept(t, distances, pose, goal=goal), rho, alpha)
        t += DT
    return t


def test_an_escape_that_led_away_from_the_goal_is_followed_by_one_the_other_way_round():
    escape = OutlineEscape(AlwaysLeft())
    t = escaping(escape, WALL_LEFT)
    first = escape.active
    assert first.side == "left"
    while escape.active is not None:  # the outline lost, 100 mm farther from the goal
        escape.propose(percept(t, (math.inf,) * 8), 600.0, -90.0)
        t += DT
    assert first.outcome == "lost the outline" and first.rho_end == 600.0
    t = escaping(escape, WALL_LEFT, t, rho=600.0)
    second = escape.active
    assert second.side == "right"
    # The obstacle is on the left: turn right on the spot, the long way round (away from
    # it), until it is beside the robot on the right ...
    out = escape.propose(percept(t, WALL_LEFT), 600.0, -90.0)
    assert out.command == MotionCommand(0.0, 90.0) and out.fired == "escape right turn"
    wall_right = (math.inf,) * 5 + (40.0, math.inf, math.inf)
    turned = Pose(0, 0, -math.pi)
    out = escape.propose(percept(t + DT, wall_right, turned), 600.0, -90.0)
    assert out.command == MotionCommand(40.0, 30.0)  # ... then the mirrored follower drives


def test_round_a_thin_walls_tip_the_outline_out_of_view_for_seconds_is_not_lost():
    # Curving round the end of a 10 mm wall, the follower sees nothing for several seconds
    # (room 42005): the escape goes on, and only a longer blank ends it.
    escape = OutlineEscape(AlwaysLeft())
    t = escaping(escape, WALL_LEFT)
    episode = escape.active
    end_of_blank = t + 5.0
    while t < end_of_blank:
        out = escape.propose(percept(t, (math.inf,) * 8), 500.0, -90.0)
        assert escape.active is episode and out.fired.startswith("escape left")
        t += DT
    escape.propose(percept(t, WALL_LEFT), 500.0, -90.0)  # the wall's other side in view
    assert escape.active is episode
    blank_from = t + DT
    t = blank_from
    while escape.active is not None:
        escape.propose(percept(t, (math.inf,) * 8), 500.0, -90.0)
        t += DT
    assert episode.outcome == "lost the outline"
    assert 5.0 < t - blank_from <= 7.0


def test_an_escape_that_lost_its_outline_nearer_the_goal_keeps_its_side():
    escape = OutlineEscape(AlwaysLeft())
    t = escaping(escape, WALL_LEFT)
    while escape.active is not None:
        escape.propose(percept(t, (math.inf,) * 8), 450.0, -90.0)
        t += DT
    escaping(escape, WALL_LEFT, t, rho=450.0)
    assert escape.active.side == "left"


class Straight:
    """A follower that goes straight on."""

    name = "straight"
    reads = frozenset({"ir0"})

    def decide(self, inputs):
        return ControlOutput(MotionCommand(40.0, 0.0), "4", ("4",))


def test_at_an_inner_corner_the_escape_turns_away_from_its_outline_before_the_avoid_level():
    corner = (40.0, 50.0, 62.0) + (math.inf,) * 5  # a wall on the left, and ahead-left

    def output(follower, distances):
        escape = OutlineEscape(follower)
        t = escaping(escape, WALL_LEFT)
        return escape.propose(percept(t, distances), 500.0, -90.0)

    # steering towards the wall on the left with the wall ahead: right, on the spot
    out = output(AlwaysLeft(), corner)
    assert out.command == MotionCommand(0.0, 90.0) and out.fired == "escape left corner"
    assert output(AlwaysLeft(), WALL_LEFT).command == MotionCommand(40.0, -30.0)  # no corner
    assert output(Straight(), corner).command == MotionCommand(40.0, 0.0)  # not steering in
    ahead_right = (40.0, 50.0, math.inf, 62.0) + (math.inf,) * 4  # not on the outline's side
    assert output(AlwaysLeft(), ahead_right).command == MotionCommand(40.0, -30.0)
    farther = (40.0, 50.0, 68.0) + (math.inf,) * 5  # ahead, but the follower has time yet
    assert output(AlwaysLeft(), farther).command == MotionCommand(40.0, -30.0)


def test_once_one_way_round_led_away_every_later_escape_to_that_goal_goes_the_other_way():
    escape = OutlineEscape(AlwaysLeft())
    t = escaping(escape, WALL_LEFT)
    while escape.active is not None:  # led away: lost 100 mm farther from the goal
        escape.propose(percept(t, (math.inf,) * 8), 600.0, -90.0)
        t += DT
    wall_right = (math.inf,) * 5 + (40.0, math.inf, math.inf)
    sides = []
    for _ in range(2):  # each of the next two leaves the outline nearer the goal
        t = escaping(escape, wall_right, t, rho=600.0, alpha=90.0)
        sides.append(escape.active.side)
        escape.propose(percept(t, wall_right, Pose(10, 0)), 560.0, -30.0)
        assert escape.active is None and escape.episodes[-1].outcome == "left the outline"
        t += DT
    assert sides == ["right", "right"]
    t = escaping(escape, WALL_LEFT, t, rho=560.0)  # even with the obstacle on the left
    assert escape.active.side == "right"
    other = Goal(0.0, 900.0)  # a new goal: a new start, on the side the obstacle is seen
    escape.propose(percept(t, WALL_LEFT, goal=other), 900.0, -90.0)
    assert escape.active is None
    escaping(escape, WALL_LEFT, t + DT, rho=900.0, goal=other)
    assert escape.active.side == "left"



def test_an_escape_that_leads_far_away_turns_back_and_the_next_may_lead_twice_as_far():
    # Room 43016: the first way round a thin wall led round the whole room until the time
    # limit; a way that leads 200 mm farther from the goal is left at once.
    escape = OutlineEscape(AlwaysLeft())
    t = escaping(escape, WALL_LEFT)
    first = escape.active
    rho = 500.0
    while escape.active is not None:  # the outline in view, each tick 5 mm farther away
        rho += 5.0
        escape.propose(percept(t, WALL_LEFT), rho, -90.0)
        t += DT
    assert first.outcome == "led away" and first.rho_end == 705.0
    wall_right = (math.inf,) * 5 + (40.0, math.inf, math.inf)
    t = escaping(escape, wall_right, t, rho=705.0, alpha=90.0)
    second = escape.active
    assert second.side == "right"
    while escape.active is not None:
        rho += 5.0
        escape.propose(percept(t, wall_right), rho, 90.0)
        t += DT
    assert second.outcome == "led away" and second.rho_end == 705.0 + 405.0
    t = escaping(escape, WALL_LEFT, t, rho=rho)
    assert escape.active.side == "left"
    other = Goal(0.0, 900.0)  # a new goal: 200 mm again
    escape.propose(percept(t, WALL_LEFT, goal=other), 900.0, -90.0)
    t = escaping(escape, WALL_LEFT, t + DT, rho=900.0, goal=other)
    third, rho = escape.active, 900.0
    while escape.active is not None:
        rho += 5.0
        escape.propose(percept(t, WALL_LEFT, goal=other), rho, -90.0)
        t += DT
    assert third.outcome == "led away" and third.rho_end == 1105.0
