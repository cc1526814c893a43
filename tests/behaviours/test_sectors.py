"""Virtual sectors: the marks of the paper's exploration (section 3.3), on hand-made grids.

Maps are drawn with the top row first (y up), one character per sector:
    . unmarked   f free   # obstacle   x unreachable
"""

from __future__ import annotations

import dataclasses
import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from exmor.behaviours.explore.sectors import SectorGrid, SectorPicture, SectorState

U, F, O, X = (SectorState.UNMARKED, SectorState.FREE, SectorState.OBSTACLE,
              SectorState.UNREACHABLE)
CHAR = {U: ".", F: "f", O: "#", X: "x"}
STATE = {c: s for s, c in CHAR.items()}


def drawing(grid: SectorGrid) -> str:
    return "\n".join("".join(CHAR[grid.state((i, j))] for i in range(grid.columns))
                     for j in reversed(range(grid.rows)))


def cells(text: str, char: str) -> set[tuple[int, int]]:
    """The sectors drawn with `char` in a map (top row first)."""
    lines = text.split()
    return {(i, len(lines) - 1 - r) for r, line in enumerate(lines)
            for i, c in enumerate(line) if c == char}


def grid_from(text: str, size: float = 100.0) -> SectorGrid:
    lines = text.split()
    grid = SectorGrid(0.0, 0.0, size, len(lines[0]), len(lines))
    for char, state in STATE.items():
        grid.mark(cells(text, char), state)
    return grid


def centres(grid: SectorGrid, *sectors: tuple[int, int]) -> list[tuple[float, float]]:
    return [grid.centre(s) for s in sectors]


def four_connected(path: list[tuple[int, int]]) -> bool:
    return all(abs(a[0] - b[0]) + abs(a[1] - b[1]) == 1 for a, b in zip(path, path[1:]))


def box_ring(i0: int, j0: int, i1: int, j1: int) -> set[tuple[int, int]]:
    return {(i, j) for i in range(i0, i1 + 1) for j in range(j0, j1 + 1)
            if i in (i0, i1) or j in (j0, j1)}


# --- construction, geometry -----------------------------------------------------------------

@pytest.mark.parametrize("args", [
    (0, 0, 0, 3, 3), (0, 0, -10, 3, 3), (0, 0, math.nan, 3, 3), (0, 0, math.inf, 3, 3),
    (0, 0, 100, 0, 3), (0, 0, 100, 3, 0), (0, 0, 100, -1, 3), (math.nan, 0, 100, 3, 3),
    (0, math.inf, 100, 3, 3), (0, 0, 100, 2.5, 3),
])
def test_a_grid_refuses_a_bad_size_or_shape(args):
    with pytest.raises(ValueError):
        SectorGrid(*args)


def test_a_new_grid_is_all_unmarked_with_no_temporary_mark():
    grid = SectorGrid(-50.0, 20.0, 100.0, 4, 3)
    assert (grid.x0, grid.y0, grid.size, grid.columns, grid.rows) == (-50.0, 20.0, 100.0, 4, 3)
    assert grid.counts() == {"unmarked": 12, "free": 0, "obstacle": 0, "unreachable": 0,
                             "temporary": 0}
    assert not grid.complete
    assert not any(grid.is_temporary((i, j)) for i in range(4) for j in range(3))


def test_the_geometry_attributes_are_read_only():
    grid = SectorGrid(0, 0, 100, 2, 2)
    for name in ("x0", "y0", "size", "columns", "rows"):
        with pytest.raises(AttributeError):
            setattr(grid, name, 1)


def test_sector_of_includes_the_low_edges_and_excludes_the_high_ones():
    grid = SectorGrid(-50.0, 20.0, 100.0, 4, 3)  # x in [-50, 350), y in [20, 320)
    assert grid.sector_of(-50.0, 20.0) == (0, 0)
    assert grid.sector_of(49.999, 119.999) == (0, 0)
    assert grid.sector_of(50.0, 120.0) == (1, 1)
    assert grid.sector_of(349.999, 319.999) == (3, 2)
    assert grid.sector_of(350.0, 100.0) is None
    assert grid.sector_of(100.0, 320.0) is None
    assert grid.sector_of(-50.001, 100.0) is None
    assert grid.sector_of(100.0, 19.999) is None
    assert grid.sector_of(math.nan, 100.0) is None


def test_centre_contains_and_out_of_grid_sectors():
    grid = SectorGrid(-50.0, 20.0, 100.0, 4, 3)
    assert grid.centre((0, 0)) == (0.0, 70.0)
    assert grid.centre((3, 2)) == (300.0, 270.0)
    assert grid.sector_of(*grid.centre((2, 1))) == (2, 1)
    assert grid.contains((3, 2)) and not grid.contains((4, 0)) and not grid.contains((0, -1))
    for call in (grid.centre, grid.state, grid.is_temporary, grid.passable,
                 lambda s: grid.set_state(s, F)):
        with pytest.raises(ValueError):
            call((4, 0))


def test_states_are_set_one_by_one_or_many_at_once():
    grid = SectorGrid(0, 0, 100, 3, 2)
    grid.set_state((1, 0), F)
    grid.mark([(0, 1), (2, 1)], O)
    grid.set_state((2, 0), "unreachable")  # a str enum: the value is accepted too
    assert drawing(grid) == "#.#\n.fx"
    assert [grid.passable(s) for s in [(0, 0), (1, 0), (0, 1), (2, 0)]] == [True, True,
                                                                            False, False]
    with pytest.raises(ValueError):
        grid.set_state((0, 0), "wall")


# --- covering (steps 3-4) -------------------------------------------------------------------

def test_covering_a_single_point_is_one_sector_starting_there():
    grid = SectorGrid.covering([(120.0, -30.0)], 100.0)
    assert (grid.x0, grid.y0, grid.columns, grid.rows) == (120.0, -30.0, 1, 1)
    assert grid.sector_of(120.0, -30.0) == (0, 0)


def test_covering_adds_a_sector_when_the_far_point_lies_exactly_on_an_edge():
    grid = SectorGrid.covering([(0.0, 0.0), (300.0, 200.0)], 100.0)
    assert (grid.columns, grid.rows) == (4, 3)
    assert grid.sector_of(300.0, 200.0) == (3, 2)


def test_covering_rounds_a_partial_sector_up():
    grid = SectorGrid.covering(iter([(10.0, 5.0), (260.0, 125.0), (100.0, 50.0)]), 100.0)
    assert (grid.x0, grid.y0, grid.columns, grid.rows) == (10.0, 5.0, 3, 2)


def test_covering_holds_every_point_of_a_wall_path():
    points = [(-312.5, 40.0), (480.2, 41.0), (480.2, 777.7), (-312.5, 777.7), (0.0, 400.0)]
    grid = SectorGrid.covering(points, 60.0)
    assert all(grid.sector_of(x, y) is not None for x, y in points)
    assert (grid.columns, grid.rows) == (14, 13)  # 792.7 / 60 = 13.2; 737.7 / 60 = 12.3


@pytest.mark.parametrize("points, size", [([], 100.0), ([(0.0, 0.0)], 0.0),
                                          ([(0.0, 0.0)], -1.0), ([(math.nan, 0.0)], 100.0)])
def test_covering_refuses_no_points_a_bad_size_or_a_non_finite_point(points, size):
    with pytest.raises(ValueError):
        SectorGrid.covering(points, size)


# --- sectors on a path (step 2) -------------------------------------------------------------

def test_a_rectangle_polyline_gives_a_closed_4_connected_ring():
    grid = SectorGrid(0, 0, 100, 7, 6)
    ring = grid.sectors_on_path(centres(grid, (1, 1), (5, 1), (5, 4), (1, 4), (1, 1)))
    assert ring[0] == ring[-1] == (1, 1)
    assert four_connected(ring)
    assert len(ring) == 14 + 1 and set(ring) == box_ring(1, 1, 5, 4)
    assert ring[:6] == [(1, 1), (2, 1), (3, 1), (4, 1), (5, 1), (5, 2)]


def test_a_diagonal_through_sector_corners_steps_along_x_first():
    grid = SectorGrid(0, 0, 100, 4, 4)
    assert grid.sectors_on_path([(50, 50), (250, 250)]) == [
        (0, 0), (1, 0), (1, 1), (2, 1), (2, 2)]
    down = grid.sectors_on_path([(50, 350), (350, 50)])
    assert down == [(0, 3), (1, 3), (1, 2), (2, 2), (2, 1), (3, 1), (3, 0)]
    back = grid.sectors_on_path([(250, 250), (50, 50)])
    assert back == [(2, 2), (1, 2), (1, 1), (0, 1), (0, 0)]
    assert all(four_connected(p) for p in (down, back))


def test_a_shallow_segment_includes_every_sector_it_touches():
    grid = SectorGrid(0, 0, 100, 6, 3)
    path = grid.sectors_on_path([(10, 10), (590, 290)])  # slope ~0.48: more x steps than y
    assert four_connected(path) and path[0] == (0, 0) and path[-1] == (5, 2)
    assert len(path) == 5 + 2 + 1
    for i, j in path:  # each sector really meets the line y = 10 + (x - 10) * 280/580
        ys = [10 + (x - 10) * 280 / 580 for x in (max(10, 100 * i), min(590, 100 * i + 100))]
        assert min(ys) <= 100 * j + 100 and max(ys) >= 100 * j


def test_points_and_segment_parts_outside_the_grid_are_skipped():
    grid = SectorGrid(0, 0, 100, 3, 2)
    assert grid.sectors_on_path([(-500, 50), (250, 50)]) == [(0, 0), (1, 0), (2, 0)]
    # from very far off: the clipped part ends exactly at the inside point, not an ulp short
    assert grid.sectors_on_path([(-1e19, 50), (250, 50)]) == [(0, 0), (1, 0), (2, 0)]
    assert grid.sectors_on_path([(150, 50), (150, 900), (-1e9, 900)]) == [(1, 0), (1, 1)]
    assert grid.sectors_on_path([(-100, -100), (-100, 500), (900, 500)]) == []
    assert grid.sectors_on_path([(150, 150)]) == [(1, 1)]
    assert grid.sectors_on_path([(150, 150), (math.nan, 0), (250, 150)]) == [(1, 1), (2, 1)]
    assert grid.sectors_on_path([]) == []


def test_a_path_may_come_back_to_a_sector_but_never_repeats_it_in_a_row():
    grid = SectorGrid(0, 0, 100, 3, 1)
    path = grid.sectors_on_path([(50, 50), (60, 50), (250, 50), (240, 50), (50, 50), (55, 50)])
    assert path == [(0, 0), (1, 0), (2, 0), (1, 0), (0, 0)]


def test_a_clamped_ring_that_drifts_off_the_grid_stays_closed_and_encloses_the_obstacle():
    # one_obstacle, noise seed 0: the odometry had the loop round the box run 10 mm beyond
    # the outer wall's path along one side; skipped there, the ring had a gap, the flood
    # leaked in, nothing was enclosed and the box was circled four times (202 s, not 64 s)
    grid = SectorGrid(0, 0, 100, 6, 4)
    drifted = [(50, 50), (550, 50), (550, 350), (-10, 350), (-10, 50), (50, 50)]
    skipped = grid.sectors_on_path(drifted)
    assert (0, 2) not in skipped  # the gap
    ring = grid.sectors_on_path(drifted, clamp=True)
    assert four_connected(ring) and set(ring) == box_ring(0, 0, 5, 3)
    enclosed = grid.enclose_obstacle(ring)["unreachable"]
    assert enclosed == {(i, j) for i in range(1, 5) for j in (1, 2)}
    # far off: clamped onto the edge sectors, not skipped
    assert grid.sectors_on_path([(-1e9, 150), (150, 150)], clamp=True) == [(0, 1), (1, 1)]
    assert grid.sectors_on_path([(900, 900)], clamp=True) == [(5, 3)]


# --- the outer wall ring (steps 5-6) --------------------------------------------------------

def test_outside_a_rectangular_ring_everything_becomes_unreachable():
    grid = SectorGrid(0, 0, 100, 7, 6)
    grid.mark(grid.sectors_on_path(centres(grid, (1, 1), (5, 1), (5, 4), (1, 4), (1, 1))), O)
    outside = grid.mark_outside_unreachable()
    expected = ("xxxxxxx\n"
                "x#####x\n"
                "x#...#x\n"
                "x#...#x\n"
                "x#####x\n"
                "xxxxxxx")
    assert drawing(grid) == expected
    assert outside == cells(expected, "x")
    assert grid.counts() == {"unmarked": 6, "free": 0, "obstacle": 14, "unreachable": 22,
                             "temporary": 0}


def test_the_notch_of_an_l_shaped_ring_lies_outside():
    grid = SectorGrid(0, 0, 100, 7, 6)
    corners = centres(grid, (0, 0), (6, 0), (6, 2), (3, 2), (3, 5), (0, 5), (0, 0))
    ring = grid.sectors_on_path(corners)
    assert four_connected(ring) and ring[0] == ring[-1]
    grid.mark(ring, O)
    grid.mark_outside_unreachable()
    assert drawing(grid) == ("####xxx\n"
                             "#..#xxx\n"
                             "#..#xxx\n"
                             "#..####\n"
                             "#.....#\n"
                             "#######")


def test_the_outside_flood_ignores_known_sectors_and_moves_only_along_x_and_y():
    # a ring that touches only at corners would let an 8-neighbour fill in, not a 4-neighbour one
    grid = grid_from(".....\n"
                     "..#..\n"
                     ".#f#.\n"
                     "..#..\n"
                     ".....")
    grid.set_state((2, 2), U)
    grid.set_state((0, 0), F)  # a free sector on the edge does not seed the fill
    reached = grid.mark_outside_unreachable()
    assert drawing(grid) == ("xxxxx\n"
                             "xx#xx\n"
                             "x#.#x\n"
                             "xx#xx\n"
                             "fxxxx")
    assert (2, 2) not in reached and (0, 0) not in reached and len(reached) == 19


def test_with_nothing_unmarked_on_the_edge_nothing_becomes_unreachable():
    grid = grid_from("###\n#.#\n###")
    assert grid.mark_outside_unreachable() == set()
    assert grid.state((1, 1)) is U


# --- going round an obstacle (steps 9-13) ---------------------------------------------------

ROOM = ("##########\n"
        "#........#\n"
        "#........#\n"
        "#........#\n"
        "#........#\n"
        "#........#\n"
        "#........#\n"
        "#........#\n"
        "##########")
OBSTACLE_LOOP = box_ring(3, 2, 6, 5)  # driven round the 2x2 block (4..5, 3..4)
BLOCK = {(4, 3), (5, 3), (4, 4), (5, 4)}


def loop_path(grid: SectorGrid) -> list[tuple[int, int]]:
    return grid.sectors_on_path(centres(grid, (3, 2), (6, 2), (6, 5), (3, 5), (3, 2)))


def test_the_obstacle_steps_one_by_one_leave_the_temporary_marks_the_paper_says():
    grid = grid_from(ROOM)
    loop = loop_path(grid)
    assert set(loop) == OBSTACLE_LOOP and four_connected(loop)

    box = grid.obstacle_box(loop)  # step 9, grown by one sector
    assert box == (2, 1, 7, 6)
    box_sectors = {(i, j) for i in range(2, 8) for j in range(1, 7)}

    assert grid.mark_loop_temporary(loop) == OBSTACLE_LOOP  # step 10
    assert grid.picture().temporary == OBSTACLE_LOOP
    assert all(grid.state(s) is O for s in OBSTACLE_LOOP)

    outside = grid.mark_outside_temporary(loop, box)  # step 11
    assert outside == box_sectors - OBSTACLE_LOOP - BLOCK
    assert grid.picture().temporary == box_sectors - BLOCK
    assert not any(grid.is_temporary(s) for s in BLOCK)
    assert not grid.is_temporary((1, 1)) and not grid.is_temporary((8, 7))  # outside the box

    assert grid.mark_enclosed_unreachable(box) == BLOCK  # step 12
    assert grid.counts()["temporary"] == 32

    grid.clear_temporary()  # step 13
    assert grid.counts()["temporary"] == 0 and grid.picture().temporary == frozenset()


def test_enclosing_an_obstacle_marks_its_inside_and_keeps_the_way_round_it_open():
    grid = grid_from(ROOM)
    result = grid.enclose_obstacle(loop_path(grid))
    assert result == {"obstacle": OBSTACLE_LOOP, "unreachable": BLOCK}
    assert drawing(grid) == ("##########\n"
                             "#........#\n"
                             "#........#\n"
                             "#..####..#\n"
                             "#..#xx#..#\n"
                             "#..#xx#..#\n"
                             "#..####..#\n"
                             "#........#\n"
                             "##########")
    assert grid.counts()["temporary"] == 0
    assert not any(grid.is_temporary((i, j)) for i in range(10) for j in range(9))


def test_enclose_obstacle_does_the_same_as_its_steps():
    stepped, whole = grid_from(ROOM), grid_from(ROOM)
    loop = loop_path(stepped)
    box = stepped.obstacle_box(loop)
    stepped.mark_loop_temporary(loop)
    stepped.mark_outside_temporary(loop, box)
    stepped.mark_enclosed_unreachable(box)
    stepped.clear_temporary()
    whole.enclose_obstacle(iter(loop))  # a one-shot iterable is enough
    assert whole.picture() == stepped.picture()


def test_an_obstacle_loop_on_the_grid_border_is_clipped_and_still_encloses():
    grid = SectorGrid(0, 0, 100, 7, 6)
    loop = grid.sectors_on_path(centres(grid, (0, 0), (2, 0), (2, 2), (0, 2), (0, 0)))
    box = grid.obstacle_box(loop)
    assert box == (0, 0, 3, 3)
    grid.mark_loop_temporary(loop)
    outside = grid.mark_outside_temporary(loop, box)
    assert outside == {(3, 0), (3, 1), (3, 2), (3, 3), (0, 3), (1, 3), (2, 3)}
    grid.clear_temporary()
    assert grid.enclose_obstacle(loop)["unreachable"] == {(1, 1)}
    assert drawing(grid) == (".......\n"
                             ".......\n"
                             ".......\n"
                             "###....\n"
                             "#x#....\n"
                             "###....")


def test_a_loop_round_the_whole_grid_encloses_all_of_its_inside():
    grid = SectorGrid(0, 0, 100, 4, 4)
    loop = sorted(box_ring(0, 0, 3, 3))  # no box-border sector outside the loop: no outside
    result = grid.enclose_obstacle(loop)
    assert result["unreachable"] == {(1, 1), (2, 1), (1, 2), (2, 2)}
    assert grid.complete


def test_known_sectors_inside_a_loop_keep_their_state_and_loop_sectors_become_obstacle():
    grid = grid_from(".......\n"
                     ".ffff..\n"
                     ".ffx#..\n"
                     ".f.ff..\n"
                     ".ffff..\n"
                     ".......")
    result = grid.enclose_obstacle(box_ring(1, 1, 4, 4))
    assert result == {"obstacle": box_ring(1, 1, 4, 4), "unreachable": {(2, 2)}}
    assert drawing(grid) == (".......\n"
                             ".####..\n"
                             ".#fx#..\n"
                             ".#xf#..\n"
                             ".####..\n"
                             ".......")


def test_an_open_loop_encloses_nothing():
    grid = SectorGrid(0, 0, 100, 7, 6)
    u_shape = grid.sectors_on_path(centres(grid, (1, 4), (1, 1), (5, 1), (5, 4)))
    result = grid.enclose_obstacle(u_shape)
    assert result["unreachable"] == set()
    assert grid.counts() == {"unmarked": 42 - 11, "free": 0, "obstacle": 11, "unreachable": 0,
                             "temporary": 0}


def test_an_empty_loop_changes_nothing_and_a_loop_off_the_grid_is_refused():
    grid = SectorGrid(0, 0, 100, 3, 3)
    assert grid.enclose_obstacle([]) == {"obstacle": set(), "unreachable": set()}
    assert grid.counts()["unmarked"] == 9
    with pytest.raises(ValueError):
        grid.obstacle_box([])
    with pytest.raises(ValueError):
        grid.enclose_obstacle([(0, 0), (3, 0)])


# --- the next unmarked sector (step 7) ------------------------------------------------------

def test_an_unmarked_start_is_its_own_target():
    grid = SectorGrid(0, 0, 100, 3, 3)
    assert grid.path_to_nearest_unmarked((1, 1)) == [(1, 1)]


def test_the_nearest_unmarked_sector_is_found_breadth_first():
    grid = grid_from("fffff\n"
                     "fffff\n"
                     "ffff.\n"
                     "fffff\n"
                     ".ffff")
    path = grid.path_to_nearest_unmarked((2, 3))  # (4, 2) is 3 steps away, (0, 0) 5
    assert path[0] == (2, 3) and path[-1] == (4, 2) and len(path) == 4
    assert four_connected(path)
    grid.set_state((4, 2), F)
    path = grid.path_to_nearest_unmarked((2, 3))
    assert path[0] == (2, 3) and path[-1] == (0, 0) and len(path) == 6 and four_connected(path)
    assert grid.path_to_nearest_unmarked((2, 3)) == path  # deterministic


def test_ties_are_broken_in_the_order_plus_x_plus_y_minus_x_minus_y():
    grid = grid_from("f.f\n"
                     ".f.\n"
                     "f.f")
    assert grid.path_to_nearest_unmarked((1, 1)) == [(1, 1), (2, 1)]
    grid.set_state((2, 1), F)
    assert grid.path_to_nearest_unmarked((1, 1)) == [(1, 1), (1, 2)]
    grid.set_state((1, 2), F)
    assert grid.path_to_nearest_unmarked((1, 1)) == [(1, 1), (0, 1)]


def test_the_way_goes_round_obstacles_and_unreachable_sectors_from_an_obstacle_start():
    grid = grid_from("ffff.\n"
                     "f###x\n"
                     "fffff\n"
                     "#####")
    path = grid.path_to_nearest_unmarked((2, 0))  # the robot stands on the wall
    assert path == [(2, 0), (2, 1), (1, 1), (0, 1), (0, 2), (0, 3), (1, 3), (2, 3), (3, 3),
                    (4, 3)]
    assert all(grid.passable(s) for s in path[1:])


def test_no_way_when_the_unmarked_sectors_are_walled_off():
    grid = grid_from("ff#..\n"
                     "ff#..\n"
                     "ffx..")
    assert grid.path_to_nearest_unmarked((0, 0)) is None
    assert grid.path_to_nearest_unmarked((2, 1)) == [(2, 1), (3, 1)]  # from the wall it goes on
    with pytest.raises(ValueError):
        grid.path_to_nearest_unmarked((5, 0))


def test_unmarked_sectors_no_way_reaches_become_unreachable():
    grid = grid_from("ff#..\n"
                     "f.#.#\n"
                     "ff#.#")
    lost = grid.mark_unreachable_from((0, 0))
    assert lost == {(3, 0), (3, 1), (3, 2), (4, 2)}
    assert drawing(grid) == "ff#xx\nf.#x#\nff#x#"
    grid.set_state((1, 1), F)
    assert grid.complete
    assert grid.mark_unreachable_from((0, 0)) == set()


def test_mark_unreachable_from_a_start_inside_an_obstacle_spreads_from_it():
    grid = grid_from("..#..\n"
                     "..#..")
    assert grid.mark_unreachable_from((2, 0)) == set()  # both sides touch the start sector
    assert grid.mark_unreachable_from((0, 0)) == {(3, 0), (4, 0), (3, 1), (4, 1)}


# --- counts and pictures --------------------------------------------------------------------

def test_counts_and_complete_follow_the_marks():
    grid = grid_from("#f\nx.")
    assert grid.counts() == {"unmarked": 1, "free": 1, "obstacle": 1, "unreachable": 1,
                             "temporary": 0}
    assert not grid.complete
    grid.set_state((1, 0), F)
    assert grid.complete and grid.counts()["unmarked"] == 0


def test_a_picture_is_a_frozen_copy():
    grid = grid_from("#f.\n"
                     "x..")
    grid.mark_loop_temporary([(0, 1)])
    picture = grid.picture()
    assert isinstance(picture, SectorPicture)
    assert (picture.x0, picture.y0, picture.size, picture.columns, picture.rows) == (
        0.0, 0.0, 100.0, 3, 2)
    assert picture.states == ((X, U, U), (O, F, U))  # states[j][i]
    assert picture.temporary == frozenset({(0, 1)})
    assert picture.counts() == grid.counts() == {"unmarked": 3, "free": 1, "obstacle": 1,
                                                 "unreachable": 1, "temporary": 1}
    grid.clear_temporary()
    grid.mark([(1, 0), (2, 0), (2, 1)], F)
    assert picture.states == ((X, U, U), (O, F, U))
    assert picture.temporary == frozenset({(0, 1)}) and picture.counts()["free"] == 1
    assert grid.picture().counts() == grid.counts()
    with pytest.raises(dataclasses.FrozenInstanceError):
        picture.rows = 5  # type: ignore[misc]
    assert isinstance(picture.states, tuple) and all(isinstance(r, tuple) for r in picture.states)


# --- property: paths are always 4-connected -------------------------------------------------

X0, Y0, SIZE, COLUMNS, ROWS = -130.5, 42.25, 37.5, 11, 8
ON_EDGES_X = st.integers(0, COLUMNS - 1).map(lambda k: X0 + k * SIZE)  # corners, exactly
ON_EDGES_Y = st.integers(0, ROWS - 1).map(lambda k: Y0 + k * SIZE)
XS = st.one_of(st.floats(X0, X0 + COLUMNS * SIZE, exclude_max=True), ON_EDGES_X)
YS = st.one_of(st.floats(Y0, Y0 + ROWS * SIZE, exclude_max=True), ON_EDGES_Y)


@settings(max_examples=300, deadline=None)
@given(st.lists(st.tuples(XS, YS), min_size=1, max_size=12))
def test_sectors_on_a_path_inside_the_grid_are_consecutive_4_neighbours(points):
    grid = SectorGrid(X0, Y0, SIZE, COLUMNS, ROWS)
    path = grid.sectors_on_path(points)
    assert four_connected(path)  # also: never the same sector twice in a row
    assert path[0] == grid.sector_of(*points[0]) and path[-1] == grid.sector_of(*points[-1])
    own = [grid.sector_of(*p) for p in points]  # every point's sector is passed, in order
    own = [s for k, s in enumerate(own) if k == 0 or s != own[k - 1]]
    rest = iter(path)
    assert all(s in rest for s in own)


def test_a_region_cut_off_by_wall_sectors_is_reached_across_them_a_lone_sector_is_not():
    # column 2 is a staircase of wall-path sectors; the robot stands in column 0
    grid = SectorGrid(0.0, 0.0, 80.0, 5, 3)
    grid.mark([(2, 0), (2, 1), (2, 2)], SectorState.OBSTACLE)
    grid.mark([(0, 0), (0, 1), (0, 2), (1, 0), (1, 1), (1, 2)], SectorState.FREE)
    assert grid.path_to_nearest_unmarked((0, 1)) is None  # no passable way across
    path = grid.path_through_walls((0, 1))
    assert path is not None and path[0] == (0, 1) and grid.state(path[-1]) is SectorState.UNMARKED
    assert sum(grid.state(s) is SectorState.OBSTACLE for s in path) == 1  # one wall crossed
    grid.mark([(3, 0), (3, 1), (4, 0), (4, 1), (4, 2)], SectorState.FREE)  # only (3, 2) left
    assert grid.path_through_walls((0, 1)) is None



def test_a_blocked_step_is_planned_round_across_walls_and_through_passable_sectors():
    # column 2 is wall sectors; crossing it from (1, 1) to (2, 1) failed (a thin wall lay
    # there): the next way across takes another step, and so does a passable way
    grid = SectorGrid(0.0, 0.0, 80.0, 5, 3)
    grid.mark([(2, 0), (2, 1), (2, 2)], SectorState.OBSTACLE)
    grid.mark([(0, 0), (0, 1), (0, 2), (1, 0), (1, 1), (1, 2)], SectorState.FREE)
    first = grid.path_through_walls((1, 1))
    assert first[:2] == [(1, 1), (2, 1)]  # straight across
    grid.block_step((2, 1), (1, 1))  # either way round
    assert grid.step_blocked((1, 1), (2, 1)) and grid.step_blocked((2, 1), (1, 1))
    second = grid.path_through_walls((1, 1))
    assert second is not None and grid.state(second[-1]) is SectorState.UNMARKED
    assert all({a, b} != {(1, 1), (2, 1)} for a, b in zip(second, second[1:]))
    assert grid.state((2, 1)) is SectorState.OBSTACLE  # the marks stay as they were
    grid.set_state((2, 1), SectorState.FREE)  # now passable, the step still is not taken
    assert grid.path_to_nearest_unmarked((1, 1)) is None
    grid.set_state((2, 0), SectorState.FREE)  # a way round below
    way = grid.path_to_nearest_unmarked((1, 1))
    assert way is not None and way[:3] == [(1, 1), (1, 0), (2, 0)]
    with pytest.raises(ValueError, match="not neighbours"):
        grid.block_step((0, 0), (1, 1))


def test_a_blocked_step_leaves_the_marks_of_the_papers_steps_alone():
    # step 6's flood fill is about where the ring is, not about where the robot got stuck
    grid = SectorGrid(0, 0, 100, 7, 6)
    grid.block_step((0, 0), (1, 0))
    grid.mark(grid.sectors_on_path(centres(grid, (1, 1), (5, 1), (5, 4), (1, 4), (1, 1))), O)
    grid.mark_outside_unreachable()
    assert grid.state((0, 0)) is X and grid.state((1, 0)) is X


def test_blocked_steps_open_again_all_at_once():
    grid = SectorGrid(0.0, 0.0, 80.0, 3, 1)
    grid.block_step((0, 0), (1, 0))
    assert grid.path_to_nearest_unmarked((0, 0)) == [(0, 0)]  # its own target
    grid.set_state((0, 0), SectorState.FREE)
    assert grid.path_to_nearest_unmarked((0, 0)) is None
    assert grid.unblock_steps() == 1 and grid.unblock_steps() == 0
    assert grid.path_to_nearest_unmarked((0, 0)) == [(0, 0), (1, 0)]


def test_unmarked_regions_are_the_passable_regions_that_hold_an_unmarked_sector():
    grid = grid_from("""
        ff#..
        ff#.#
        ff#x#
        ##.#f
    """)
    # the free region on the left holds no unmarked sector; the three at the top right do,
    # and the lone one at the bottom is a corner of a staircase
    assert grid.unmarked_regions() == cells("""
        ...##
        ...#.
        .....
        ..#..
    """, "#")
    assert grid.unmarked_regions(3) == {(3, 3), (4, 3), (3, 2)}
    assert grid.unmarked_regions(4) == set()
