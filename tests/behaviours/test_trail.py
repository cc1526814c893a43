"""The robot's own path as a way back (`Trail`): routes along it, never across a gap."""

from __future__ import annotations

import math

from exmor.behaviours.explore.trail import JOIN_MM, ROUTE_STEP_MM, Trail


def polyline(*corners: tuple[float, float], step: float = 2.0) -> list[tuple[float, float]]:
    """Points every `step` mm along straight pieces between `corners`."""
    out = [corners[0]]
    for (ax, ay), (bx, by) in zip(corners, corners[1:]):
        n = max(1, round(math.dist((ax, ay), (bx, by)) / step))
        out += [(ax + (bx - ax) * k / n, ay + (by - ay) * k / n) for k in range(1, n + 1)]
    return out


def walked(*corners: tuple[float, float]) -> Trail:
    trail = Trail()
    for x, y in polyline(*corners):
        trail.add(x, y)
    return trail


def test_the_trail_keeps_a_point_every_spacing_mm():
    trail = walked((0, 0), (200, 0))
    assert len(trail) == 21
    assert all(math.dist(a, b) >= trail.spacing for a, b in zip(trail.points, trail.points[1:]))


def test_the_way_back_round_a_thin_wall_goes_round_its_tip_not_across_it():
    # up the left side of a wall at x = 0 (tip at y = 300), round the tip, down the right
    # side: the two sides are 70 mm apart, the wall between them
    trail = walked((-35, 0), (-35, 330), (35, 330), (35, 0))
    route = trail.route(lambda p: p[0] < -30 and p[1] < 20)
    assert route is not None
    assert max(y for _, y in route) >= 320  # round the tip
    assert all(math.dist(a, b) <= ROUTE_STEP_MM + trail.spacing for a, b in zip(route, route[1:]))
    assert route[-1][0] < -30 and route[-1][1] < 20


def test_where_the_path_crossed_itself_the_way_back_takes_the_short_cut():
    # a figure with a crossing at (100, 0): out along y = 0, a loop up and round, back
    # through (100, 0) going down
    trail = walked((0, 0), (300, 0), (300, 200), (100, 200), (100, -200))
    route = trail.route(lambda p: p[0] < 5 and abs(p[1]) < 5)
    length = sum(math.dist(a, b) for a, b in zip(route, route[1:]))
    assert length < 400  # down to the crossing and left: 300 mm, not the 1,000 mm loop
    assert all(abs(y) <= JOIN_MM or x == 100 for x, y in route)


def test_a_jump_in_the_odometry_is_no_way_to_go():
    trail = walked((0, 0), (200, 0))
    for x, y in polyline((200, 100), (400, 100)):  # a pose correction moved it 100 mm
        trail.add(x, y)
    assert trail.route(lambda p: p[0] < 5) is None


def test_no_way_back_when_no_point_of_the_path_will_do():
    trail = walked((0, 0), (200, 0))
    assert trail.route(lambda p: p[1] > 50) is None
    assert Trail().route(lambda p: True) is None
