"""Finding the line and column where a TOML key is set."""

import pytest

from exmor.toml_positions import locate, with_position

TEXT = """\
name = "x"
width = 600
start = { x = 60, y = 60, heading = 90 }

[[obstacle]]
shape = "box"
x = 1

[[obstacle]]
shape = "circle"
r = "ten"

[names.ir]
close = 50
"""


def test_top_level_key():
    assert locate(TEXT, "width") == (2, 9)


def test_key_inside_an_inline_table():
    assert locate(TEXT, "start.y") == (3, 23)


def test_key_of_the_nth_array_table():
    assert locate(TEXT, "obstacle[1].r") == (11, 5)
    assert locate(TEXT, "obstacle[0].x") == (7, 5)


def test_key_of_a_dotted_table():
    assert locate(TEXT, "names.ir.close") == (14, 9)


def test_a_missing_key_points_at_its_table():
    assert locate(TEXT, "obstacle[1].x") == (9, 3)
    assert locate(TEXT, "height") == (1, 1)


def test_a_missing_inline_key_points_at_its_table_value():
    assert locate(TEXT, "start.z") == (3, 9)


def test_source_with_position():
    assert with_position("w.toml", TEXT, "width") == "w.toml:2:9"
    assert with_position("w.toml", "", "obstacle[3].r") == "w.toml:1:1"


def test_an_element_of_an_array_value_is_on_its_key_line():
    assert locate(TEXT, "start.heading") == (3, 37)
    text = 'width = 1\n[[obstacle]]\npoints = [[1, 2], [3, "a"]]\n'
    assert locate(text, "obstacle[0].points[1]") == (3, 10)


def test_a_table_itself_and_a_key_position():
    assert locate(TEXT, "obstacle[1]") == (9, 3)
    assert locate(TEXT, "obstacle[1].r", at_key=True) == (11, 1)


def test_an_unknown_key_inside_an_inline_table():
    assert locate(TEXT, "start.heading", at_key=True) == (3, 27)


def test_a_quoted_key():
    text = '[names.v]\nv = 1\n"very fast" = 200\n'
    assert locate(text, 'names.v."very fast"') == (3, 15)


def test_a_quoted_key_with_a_letter_beyond_ascii_is_found_and_shown_as_written(tmp_path):
    # `"wïdth" = 3` was put at 1:1 as "w\u00efdth", and in an options file at its table
    from exmor.khepera.twin.world_file import WorldError, load_world
    from exmor.toml_text import toml_key

    assert toml_key("wïdth") == '"wïdth"' and toml_key("width") == "width"
    text = 'name = "t"\nwidth = 600\nheight = 450\n"wïdth" = 3\n'
    assert locate(text, toml_key("wïdth"), at_key=True) == (4, 1)
    world = tmp_path / "room.toml"
    world.write_text(text, encoding="utf-8")
    with pytest.raises(WorldError) as caught:
        load_world(world)
    assert caught.value.problems[0].startswith(f'{world}:4:1: "wïdth": unknown key')
