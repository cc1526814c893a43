"""The world file: every shape, defaults, exact error messages, round trip, the examples."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from exmor.body import KHEPERA_I
from exmor.khepera.twin.world import SURFACE_REFLECTANCE, Obstacle, World
from exmor.khepera.twin.world_file import WorldError, load_world, parse_world

HERE = Path(__file__).parent
EXAMPLES = Path(__file__).parents[3] / "examples" / "worlds"
INVALID = sorted((HERE / "invalid_worlds").glob("*.toml"))

ALL_SHAPES = """
name = "all shapes"
width = 800
height = 500
light = "daylight"
start = { x = 60, y = 70, heading = -45.5 }

[[obstacle]]
shape = "box"
x = 200
y = 150
w = 100
h = 50

[[obstacle]]
shape = "circle"
x = 500
y = 300
r = 40
surface = "black"

[[obstacle]]
shape = "polygon"
points = [[600, 50], [700, 80], [650, 150]]
surface = 0.55

[[obstacle]]
shape = "wall"
from = [100, 400]
to = [300, 420.5]
"""


def test_every_shape_and_surface_is_read():
    world = parse_world(ALL_SHAPES, "all.toml")
    assert (world.name, world.width, world.height, world.light) == ("all shapes", 800, 500,
                                                                   "daylight")
    assert world.start == (60, 70, -45.5)
    box, circle, polygon, wall = world.obstacles
    assert (box.shape, dict(box.params), box.reflectance) == (
        "box", {"x": 200, "y": 150, "w": 100, "h": 50}, 1.0)
    assert (circle.shape, dict(circle.params)) == ("circle", {"x": 500, "y": 300, "r": 40})
    assert circle.reflectance == SURFACE_REFLECTANCE["black"] == 0.3
    assert polygon.params["points"] == ((600, 50), (700, 80), (650, 150))
    assert polygon.reflectance == 0.55
    assert dict(wall.params) == {"from": (100, 400), "to": (300, 420.5), "thickness": 10}


def test_defaults_name_from_file_stem_darkness_and_lower_left_start(tmp_path):
    path = tmp_path / "my_arena.toml"
    path.write_text("width = 600\nheight = 450\n")
    world = load_world(path)
    assert world.name == "my_arena"
    assert world.light == "darkness"
    assert world.start == (60, 60, 90)
    assert world.obstacles == ()
    assert parse_world("width = 300\nheight = 300\nstart = { x = 100, y = 90 }\n").start == (
        100, 90, 90)


@pytest.mark.parametrize("path", INVALID, ids=lambda p: p.stem)
def test_invalid_file_message_names_file_key_and_expected_form(path):
    expected = [line.removeprefix("# expect: ").replace("{file}", str(path))
                for line in path.read_text().splitlines() if line.startswith("# expect: ")]
    with pytest.raises(WorldError) as caught:
        load_world(path)
    assert list(caught.value.problems) == expected


def test_every_problem_of_a_world_file_is_told_at_once_in_the_order_of_the_file():
    text = ('width = 600\nheight = -450\nlight = "dusk"\nstart = { x = 100, y = "up" }\n'
            '[[obstacle]]\nshape = "box"\nx = 1\ny = 1\nw = 0\nh = 5\ncolour = "red"\n'
            '[[obstacle]]\nshape = "circle"\nx = 300\ny = 200\nr = 20\nsurface = "grey"\n')
    with pytest.raises(WorldError) as caught:
        parse_world(text, "w.toml")
    assert caught.value.problems == (
        "w.toml:2:10: height: expected a positive number (mm), got -450",
        'w.toml:3:9: light: expected one of "darkness", "daylight", got "dusk"',
        'w.toml:4:24: start.y: expected a number (mm), got "up"',
        "w.toml:9:5: obstacle[0].w: expected a positive number (mm), got 0",
        'w.toml:11:1: obstacle[0].colour: unknown key (did you mean surface?); allowed for a box: shape, x, y, w, h, '
        "surface",
        'w.toml:17:11: obstacle[1].surface: expected "white", "black" or a number from 0 to 1, '
        'got "grey"')
    assert str(caught.value) == "\n".join(caught.value.problems)


def test_the_message_shape_from_the_brief():
    circle = '[[obstacle]]\nshape = "circle"\nx = 1\ny = 1\nr = 1\n'
    text = 'width = 600\nheight = 450\n' + circle * 2
    text += '[[obstacle]]\nshape = "circle"\nx = 300\ny = 300\nr = "ten"\n'
    with pytest.raises(WorldError, match=r'^worlds/bad\.toml:17:5: obstacle\[2\]\.r: expected a '
                                         r'positive number \(mm\), got "ten"$'):
        parse_world(text, "worlds/bad.toml")


def test_world_error_is_a_value_error():
    assert issubclass(WorldError, ValueError)


@pytest.mark.parametrize("text, message", [
    ("width = 0\nheight = 10", 'x.toml:1:9: width: expected a positive number (mm), got 0'),
    ("width = true\nheight = 10", 'x.toml:1:9: width: expected a positive number (mm), got true'),
    ("width = inf\nheight = 10", 'x.toml:1:9: width: expected a positive number (mm), got inf'),
    ("width = 600\nheight = 450\nname = 5", 'x.toml:3:8: name: expected a string, got 5'),
    ("width = 600\nheight = 450\nstart = 5",
     'x.toml:3:9: start: expected a table { x = ..., y = ..., heading = ... }, got 5'),
    ("width = 600\nheight = 450\nstart = { x = 100, y = 100, angle = 3 }",
     'x.toml:3:29: start.angle: unknown key; allowed in start: x, y, heading'),
    ("width = 600\nheight = 450\nstart = { y = 100 }",
     'x.toml:3:9: start.x: missing; expected a number (mm)'),
    ('width = 600\nheight = 450\n[[obstacle]]\nx = 1',
     'x.toml:3:3: obstacle[0].shape: missing; expected one of "box", "circle", "polygon", "wall"'),
    ('width = 600\nheight = 450\n[[obstacle]]\nshape = "box"\nx = 1\ny = 1\nw = 5',
     'x.toml:3:3: obstacle[0].h: missing; expected a positive number (mm)'),
    ('width = 600\nheight = 450\n[[obstacle]]\nshape = "wall"\nfrom = [1, 2]\nto = [5, 5]\n'
     'thickness = -1', 'x.toml:7:13: obstacle[0].thickness: expected a positive number (mm), got -1'),
    ('width = 600\nheight = 450\n[[obstacle]]\nshape = "wall"\nfrom = [1, 2, 3]\nto = [5, 5]',
     'x.toml:5:8: obstacle[0].from: expected [x, y] (mm), got [1, 2, 3]'),
    ('width = 600\nheight = 450\n[[obstacle]]\nshape = "polygon"\n'
     'points = [[0, 0], [10, 0], [20, 0]]',
     'x.toml:5:10: obstacle[0].points: the points enclose no area; expected a polygon with area'),
    ('width = 600\nheight = 450\n[[obstacle]]\nshape = "circle"\nx = 1\ny = 1\nr = 1\n'
     'surface = "grey"',
     'x.toml:8:11: obstacle[0].surface: expected "white", "black" or a number from 0 to 1, '
     'got "grey"'),
])
def test_more_error_messages(text, message):
    with pytest.raises(WorldError) as caught:
        parse_world(text, "x.toml")
    assert str(caught.value) == message


def test_syntax_error_at_end_of_document_still_has_line_and_column():
    with pytest.raises(WorldError) as caught:
        parse_world("width = 600\nheight = ", "end.toml")
    assert str(caught.value) == "end.toml:2:10: Invalid value (TOML syntax)"


def test_missing_file_names_the_file(tmp_path):
    with pytest.raises(WorldError, match=r"nowhere\.toml: cannot read"):
        load_world(tmp_path / "nowhere.toml")


def test_start_check_uses_the_body_radius():
    text = "width = 600\nheight = 450\nstart = { x = 20, y = 200 }"
    with pytest.raises(WorldError):
        parse_world(text)
    assert parse_world(text, body_radius=15).start[:2] == (20, 200)


def test_round_trip_through_to_toml():
    world = parse_world(ALL_SHAPES, "all.toml")
    again = parse_world(world.to_toml(), "again.toml")
    assert again == world
    assert hash(again) == hash(world)


def test_round_trip_keeps_awkward_names_and_fractions():
    world = World('a "quoted"\\ name\twith ünïcode\x7f', 333.25, 210.5, "darkness",
                  (100.125, 105.5, 12.75),
                  (Obstacle.box(200.5, 20, 30, 40, reflectance=0.123456789),
                   Obstacle.wall((10, 190), (300, 190), thickness=2.5),
                   Obstacle.polygon([(250, 100), (300, 120), (280, 160)], reflectance=0.3)))
    assert parse_world(world.to_toml()) == world


@pytest.mark.parametrize("path", sorted(EXAMPLES.glob("*.toml")), ids=lambda p: p.stem)
def test_example_world_loads_round_trips_and_starts_clear(path):
    world = load_world(path)
    x, y, _ = world.start
    assert world.body_overlap(x, y, KHEPERA_I.radius) is None
    assert parse_world(world.to_toml()) == world
    assert not world.occupied(np.array([x]), np.array([y]))[0]


def test_the_five_example_worlds_are_there():
    names = {p.stem for p in EXAMPLES.glob("*.toml")}
    assert {"empty", "one_obstacle", "several_obstacles", "l_room", "labyrinth"} <= names


def test_several_obstacles_has_a_circle_a_polygon_and_darker_surfaces():
    world = load_world(EXAMPLES / "several_obstacles.toml")
    shapes = {o.shape for o in world.obstacles}
    assert {"circle", "polygon"} <= shapes and len(world.obstacles) >= 3
    assert sum(o.reflectance < 1.0 for o in world.obstacles) >= 2


def test_labyrinth_is_built_from_walls():
    world = load_world(EXAMPLES / "labyrinth.toml")
    assert world.obstacles and all(o.shape == "wall" for o in world.obstacles)


def test_occupied_and_geometry_of_a_world():
    world = parse_world((EXAMPLES / "one_obstacle.toml").read_text())
    xs, ys = np.array([300, 100, 650, 300]), np.array([225, 100, 100, 149])
    assert world.occupied(xs, ys).tolist() == [True, False, True, False]
    assert world.geometry is world.geometry  # built once
    assert world.geometry.arena_index == len(world.obstacles)
    assert world.reflectances.tolist() == [1.0, 1.0]
    assert world.describe_index(0) == "obstacle[0] (box)"
    assert world.describe_index(1) == "the arena wall"


def test_an_obstacle_partly_outside_the_arena_is_allowed():
    world = parse_world('width = 600\nheight = 450\n[[obstacle]]\nshape = "circle"\n'
                        'x = 600\ny = 225\nr = 50\n')
    assert len(world.obstacles) == 1


def test_direct_construction_checks_light_and_size():
    with pytest.raises(ValueError):
        World("w", 100, 100, light="dusk")
    with pytest.raises(ValueError):
        World("w", -1, 100)

_WORLD_LINES = st.sampled_from([
    'name = "w"', "width = 600", "height = 450", "width = -3", "height = 1e400",
    'light = "darkness"', 'light = "moon"', "start = { x = 60, y = 60, heading = 90 }",
    "start = { x = 1 }", "[[obstacle]]", 'shape = "box"', 'shape = "circle"',
    'shape = "polygon"', 'shape = "wall"', "x = 100", "y = 100", "w = 50", "h = 50",
    "r = 20", "points = [[0, 0], [10, 0], [5, 8]]", "points = [[0, 0]]", "from = [0, 0]",
    "to = [100, 0]", "thickness = 15", "surface = 0.6", 'surface = "chrome"', "x = nan",
    "[obstacle]", "= 3", '"', "[[", "x = [1, 2]", "",
])


@settings(max_examples=300, deadline=None)
@given(st.lists(_WORLD_LINES, max_size=14))
def test_any_mix_of_world_lines_gives_a_world_or_a_positioned_world_error(lines):
    text = "\n".join(lines) + "\n"
    try:
        world = parse_world(text, "w.toml")
    except WorldError as exc:
        assert str(exc).startswith("w.toml:")  # FILE:LINE:COL (or FILE: for the whole file)
    else:
        assert isinstance(world, World) and world.width > 0 and world.height > 0


@settings(max_examples=200, deadline=None)
@given(st.text(max_size=200))
def test_any_text_gives_a_world_or_a_world_error(text):
    try:
        parse_world(text, "w.toml")
    except WorldError as exc:
        assert str(exc).startswith("w.toml")


def test_a_world_file_is_read_once_per_process_until_it_changes(tmp_path):
    # exmor compare's trials share the worker's World (and its packed geometry); an
    # edited file is read again.
    path = tmp_path / "room.toml"
    path.write_text('width = 400\nheight = 300\n', encoding="utf-8")
    first = load_world(path)
    assert load_world(path) is first
    path.write_text('width = 500\nheight = 300\n', encoding="utf-8")
    edited = load_world(path)
    assert edited is not first and edited.width == 500
    bad = tmp_path / "bad.toml"
    bad.write_text('width = "wide"\nheight = 300\n', encoding="utf-8")
    for _ in range(2):  # a problem is told every time, not remembered as a world
        with pytest.raises(WorldError, match="width"):
            load_world(bad)


def test_an_unknown_array_of_tables_is_placed_at_its_first_header_with_what_it_meant():
    text = ('width = 600\nheight = 450\n\n[[obstacles]]\nshape = "box"\nx = 1\ny = 1\n'
            'w = 50\nh = 50\n')
    with pytest.raises(WorldError) as caught:
        parse_world(text, "w.toml")
    assert caught.value.problems[0].startswith(  # it said 1:1, the top of the file
        "w.toml:4:3: obstacles: unknown key (did you mean obstacle?)")


def test_a_shape_or_key_in_other_words_is_given_the_world_file_s_word():
    text = ('width = 600\nheight = 450\nlight = "daylite"\n[[obstacle]]\nshape = "cylinder"\n'
            'x = 300\ny = 200\nr = 20\n[[obstacle]]\nshape = "box"\nx = 1\ny = 1\n'
            'width = 50\nheight = 50\n')
    with pytest.raises(WorldError) as caught:
        parse_world(text, "w.toml")
    problems = "\n".join(caught.value.problems)
    assert 'got "daylite" (did you mean "daylight"?)' in problems
    assert 'got "cylinder" (did you mean "circle"?)' in problems
    assert "obstacle[1].width: unknown key (did you mean w?)" in problems
    assert "obstacle[1].height: unknown key (did you mean h?)" in problems
