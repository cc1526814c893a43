"""Every TOML reader: nesting beyond the limit is one positioned message (no RecursionError),
and no number read from a file may be NaN or infinite."""

from __future__ import annotations

import re
import subprocess
import sys
import tomllib

import pytest

from exmor.calibration import CalibrationError, builtin_profile, load_profile
from exmor.khepera.twin.world_file import WorldError, load_world
from exmor.language.names_file import NamesFileError, load_names
from exmor.language.vocabulary import CATEGORIES
from exmor.session.options import SECTIONS, OptionsError, load_options
from exmor.toml_reader import MAX_NESTING, TomlError, nesting_position, read_toml
from tests.conftest import ROOT

DEEP = 5000
LIMIT = f"tables and arrays nested more than {MAX_NESTING} deep"


def _deep(form: str, depth: int, key: str = "deep") -> str:
    """A line (or two) nesting `depth` containers in one of TOML's four ways."""
    if form == "array":
        return f"{key} = " + "[" * depth + "]" * depth
    if form == "inline table":
        return f"{key} = " + "{ a = " * depth + "1" + " }" * depth
    if form == "dotted key":
        return ".".join([key] * (depth + 1)) + " = 1"
    return "[" + ".".join([key] * depth) + "]\nx = 1"  # a table header


FORMS = ["array", "inline table", "dotted key", "table header"]
FIRST_COLUMN = {"array": 7 + MAX_NESTING + 1, "inline table": 7 + 6 * MAX_NESTING + 1,
                "dotted key": 1 + 5 * (MAX_NESTING + 1) - 1, "table header": 1 + 5 * MAX_NESTING}
"""Where the limit is passed on the line `_deep(form, ...)` with key "deep" writes."""


@pytest.mark.parametrize("form", FORMS)
@pytest.mark.parametrize("depth", [MAX_NESTING - 1, MAX_NESTING, MAX_NESTING + 1, DEEP])
def test_nesting_is_refused_exactly_past_the_limit_where_it_passes(form, depth):
    text = "# a comment [[[[ {{{{\nname = \"a [[ string\"\n" + _deep(form, depth)
    if depth <= MAX_NESTING:
        assert read_toml(text)
        assert nesting_position(text, MAX_NESTING) is None
        return
    with pytest.raises(TomlError) as caught:
        read_toml(text)
    error = caught.value
    assert (error.line, error.column) == (3, FIRST_COLUMN[form])
    assert error.message("f.toml") == (f"f.toml:3:{FIRST_COLUMN[form]}: {LIMIT}; expected at "
                                       f"most {MAX_NESTING} levels (TOML syntax)")


def test_syntax_errors_keep_their_position():
    with pytest.raises(TomlError) as caught:
        read_toml("a = 1\nb = = 2\n")
    assert (caught.value.line, caught.value.column) == (2, 5)


@pytest.mark.parametrize("line, said", [("close = 4,5", "4.5, not 4,5"),
                                        ("x = -12,75", "-12.75, not -12,75"),
                                        ("width = 500,5  # mm", "500.5, not 500,5")])
def test_a_decimal_comma_is_named_with_the_number_it_stands_for(line, said):
    with pytest.raises(TomlError) as caught:
        read_toml(f"[t]\n{line}\n")
    assert caught.value.line == 2
    assert caught.value.reason.endswith(f"; numbers take a decimal point: {said}")


def test_a_comma_between_other_things_gets_no_decimal_hint():
    for text in ("b = 3,\n", "a = [1,2]\nb = 3, 4\n", 'name = "x",5\n'):
        with pytest.raises(TomlError) as caught:
            read_toml(text)
        assert "decimal point" not in caught.value.reason, text


@pytest.mark.parametrize("path", ["C:\\Users\\anna\\cal.toml", "D:\\kurs\\cal.toml"])
def test_a_windows_path_in_double_quotes_is_told_how_to_write_it(path):
    # \U starts a hex escape ("Invalid hex value"), \k is no escape at all
    with pytest.raises(TomlError) as caught:
        read_toml(f'[sensors]\nprofile = "{path}"\n')
    assert caught.value.line == 2
    assert "write a Windows path in single quotes" in caught.value.reason
    assert read_toml(f"[sensors]\nprofile = '{path}'\n") == {"sensors": {"profile": path}}


def test_every_shipped_toml_file_reads_as_tomllib_reads_it():
    files = [*ROOT.glob("examples/**/*.toml"), *ROOT.glob("exmor/data/**/*.toml"),
             *ROOT.glob("tests/**/valid*/**/*.toml")]
    assert len(files) >= 7
    for path in files:
        text = path.read_text(encoding="utf-8")
        assert read_toml(text) == tomllib.loads(text), path


def _profile_text() -> str:
    return builtin_profile("darkness").to_toml()


READERS = {
    "world": ("width = 600\nheight = 450\n", load_world, WorldError),
    "options": ("[motor]\nspeed_limit = 10\n", load_options, OptionsError),
    "profile": (None, load_profile, CalibrationError),
    "names": ("[names.ir]\nclose = 45\n", load_names, NamesFileError),
}


def _messages(error: Exception) -> list[str]:
    if isinstance(error, NamesFileError):
        return [f"{d.file}:{d.line}:{d.col}: {d.message}" for d in error.diagnostics]
    return list(getattr(error, "problems", None) or [str(error)])


@pytest.mark.parametrize("form", FORMS)
@pytest.mark.parametrize("reader", READERS)
def test_every_reader_gives_one_positioned_message_for_deep_nesting(tmp_path, reader, form):
    head, load, error = READERS[reader]
    head = head if head is not None else _profile_text()
    path = tmp_path / f"{reader}.toml"
    path.write_text(_deep(form, DEEP) + "\n" + head)
    with pytest.raises(error) as caught:
        load(path)
    assert _messages(caught.value) == [f"{path}:1:{FIRST_COLUMN[form]}: {LIMIT}; expected at "
                                       f"most {MAX_NESTING} levels (TOML syntax)"]


@pytest.mark.parametrize("flag", ["--world", "--options"])
def test_exmor_run_refuses_a_deeply_nested_file_with_exit_2_and_no_traceback(tmp_path, flag):
    path = tmp_path / "deep.toml"
    path.write_text(_deep("array", DEEP) + "\nwidth = 600\nheight = 450\n")
    done = subprocess.run([sys.executable, "-m", "exmor", "run", flag, str(path),
                           "--max-time", "1"], capture_output=True, text=True, cwd=ROOT)
    assert done.returncode == 2
    assert done.stderr.strip() == (f"exmor run: {path}:1:{FIRST_COLUMN['array']}: {LIMIT}; "
                                   f"expected at most {MAX_NESTING} levels (TOML syntax)")


NON_FINITE = ["nan", "inf", "-inf", "+nan"]

WORLD_NUMBERS = {
    "width": "width = {v}\nheight = 450\n",
    "height": "width = 600\nheight = {v}\n",
    "start.x": "width = 600\nheight = 450\nstart = {{ x = {v}, y = 60 }}\n",
    "start.y": "width = 600\nheight = 450\nstart = {{ x = 60, y = {v} }}\n",
    "start.heading": "width = 600\nheight = 450\nstart = {{ x = 60, y = 60, heading = {v} }}\n",
    "obstacle[0].x": "width = 600\nheight = 450\n[[obstacle]]\nshape = \"circle\"\nx = {v}\n"
                     "y = 200\nr = 5\n",
    "obstacle[0].r": "width = 600\nheight = 450\n[[obstacle]]\nshape = \"circle\"\nx = 200\n"
                     "y = 200\nr = {v}\n",
    "obstacle[0].h": "width = 600\nheight = 450\n[[obstacle]]\nshape = \"box\"\nx = 200\n"
                     "y = 200\nw = 5\nh = {v}\n",
    "obstacle[0].points[1]": "width = 600\nheight = 450\n[[obstacle]]\nshape = \"polygon\"\n"
                             "points = [[1, 1], [100, {v}], [1, 100]]\n",
    "obstacle[0].to": "width = 600\nheight = 450\n[[obstacle]]\nshape = \"wall\"\n"
                      "from = [200, 200]\nto = [{v}, 300]\n",
    "obstacle[0].thickness": "width = 600\nheight = 450\n[[obstacle]]\nshape = \"wall\"\n"
                             "from = [200, 200]\nto = [300, 300]\nthickness = {v}\n",
    "obstacle[0].surface": "width = 600\nheight = 450\n[[obstacle]]\nshape = \"box\"\nx = 200\n"
                           "y = 200\nw = 5\nh = 5\nsurface = {v}\n",
}


def _refused(path, load, error, key: str, value: str) -> None:
    with pytest.raises(error) as caught:
        load(path)
    messages = _messages(caught.value)
    assert len(messages) == 1, messages
    shown = value.lstrip("+")
    assert re.fullmatch(rf"{re.escape(str(path))}:\d+:\d+: {re.escape(key)}: .*", messages[0]), \
        messages
    assert shown in messages[0] or "finite" in messages[0], messages


@pytest.mark.parametrize("value", NON_FINITE)
@pytest.mark.parametrize("key", WORLD_NUMBERS)
def test_a_world_refuses_non_finite_numbers_naming_the_key(tmp_path, key, value):
    path = tmp_path / "w.toml"
    path.write_text(WORLD_NUMBERS[key].format(v=value))
    _refused(path, load_world, WorldError, key, value)


NUMERIC_OPTIONS = [f"{table}.{s.key}" for table, cls in SECTIONS.items() for s in cls.SETTINGS
                   if s.kind in ("int", "float", "speed")]


@pytest.mark.parametrize("value", NON_FINITE)
@pytest.mark.parametrize("key", NUMERIC_OPTIONS)
def test_options_refuse_non_finite_numbers_naming_the_key(tmp_path, key, value):
    table, name = key.split(".")
    path = tmp_path / "options.toml"
    path.write_text(f"[{table}]\n{name} = {value}\n")
    _refused(path, load_options, OptionsError, key, value)


@pytest.mark.parametrize("value", NON_FINITE)
@pytest.mark.parametrize("category", list(CATEGORIES))
def test_named_values_refuse_non_finite_numbers_naming_the_key(tmp_path, category, value):
    path = tmp_path / "names.toml"
    path.write_text(f"[names.{category}]\nsome_name = {value}\n")
    _refused(path, load_names, NamesFileError, f"names.{category}.some_name", value)


PROFILE_NUMBERS = {
    "max_range": (r"max_range = \S+", "max_range = {v}"),
    "detection_threshold": (r"detection_threshold = \S+", "detection_threshold = {v}"),
    "distances[0]": (r"distances = \[[^,]+", "distances = [{v}"),
    "sensor.3.raw[0]": (r"(\[sensor\.3\][^\n]*\nraw = \[)[^,]+", r"\g<1>{v}"),
}


@pytest.mark.parametrize("value", NON_FINITE)
@pytest.mark.parametrize("key", PROFILE_NUMBERS)
def test_a_calibration_profile_refuses_non_finite_numbers_naming_the_key(tmp_path, key, value):
    pattern, replacement = PROFILE_NUMBERS[key]
    text, changed = re.subn(pattern, replacement.format(v=value), _profile_text(), count=1)
    assert changed == 1
    path = tmp_path / "profile.toml"
    path.write_text(text)
    _refused(path, load_profile, CalibrationError, key, value)
