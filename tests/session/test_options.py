"""The options file: defaults, checks with positions, round trips, saving, where it lives."""

from __future__ import annotations

import math
import os
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from exmor.calibration import CalibrationError, builtin_profile, save_profile
from exmor.language.names import DEFAULT_NAMES
from exmor.session.options import (GoalOptions, LinkOptions, LoopOptions, MotorOptions,
                                   Options, OptionsError, RobotOptions, SensorOptions,
                                   default_options_path, dump_options, load_options,
                                   parse_options, resolve_profile, save_options)


def problems(text: str) -> list[str]:
    with pytest.raises(OptionsError) as caught:
        parse_options(text, "opts.toml")
    assert str(caught.value) == "\n".join(caught.value.problems)
    return list(caught.value.problems)


# --- defaults -----------------------------------------------------------------------------

def test_a_robot_model_brings_its_body_and_units_unless_the_file_sets_them():
    epuck = Options().replace(robot=RobotOptions(model="epuck"))
    assert (epuck.robot.body().wheel_base, epuck.robot.body().radius) == (53.0, 35.5)
    # motor.speed_limit counts Khepera I units (8.33 mm/s): 20 is 167 mm/s, above the
    # e-puck's 1000 steps/s (129 mm/s), so the e-puck gets its top speed.
    assert epuck.wheel_limit() == 1000
    assert epuck.output_limits().max_speed == pytest.approx(128.8, abs=0.1)
    slow = epuck.replace(motor=epuck.motor.replace(speed_limit=6))  # 50 mm/s
    assert slow.wheel_limit() == 388
    k2 = Options().replace(robot=RobotOptions(model="khepera2", wheel_base=56.0))
    assert k2.wheel_limit() == 20 and k2.robot.body().wheel_base == 56.0
    with pytest.raises(OptionsError, match="robot.model: \"epuk\" is not an allowed value "
                                           "\\(did you mean \"epuck\"\\?\\)"):
        RobotOptions(model="epuk")


def test_a_rate_the_robot_does_not_speak_is_refused_at_its_position():
    text = '[robot]\nmodel = "khepera1"\n[link]\nbaud = 57600\n'
    with pytest.raises(OptionsError) as err:
        parse_options(text, "opts.toml")
    assert list(err.value.problems) == [
        "opts.toml:4:8: link.baud: 57600 is not a rate Khepera I speaks; allowed: 9600, 19200, "
        "38400, or 0 for its usual 9600"]
    k2 = parse_options(text.replace("khepera1", "khepera2"), "opts.toml")
    assert k2.baud() == 57600
    epuck = parse_options('[robot]\nmodel = "epuck"\n', "opts.toml")
    assert epuck.baud() == 115200


def test_the_defaults():
    o = Options()
    assert o.names == DEFAULT_NAMES
    assert (o.motor.speed_limit, o.motor.forward_speed) == (20, "slow")
    assert (o.goal.distance_tolerance, o.goal.heading_tolerance) == (10.0, 5.0)
    assert (o.robot.model, o.robot.wheel_base, o.robot.body_radius) == ("khepera1", 0.0, 0.0)
    body = o.robot.body()  # 0 means the model's own
    assert (body.wheel_base, body.radius) == (53.0, 27.5)
    assert (o.link.baud, o.link.timeout, o.link.retries, o.link.terminator) == (
        0, 0.5, 2, "LF")
    assert o.baud() == 9600  # 0 means the model's usual rate
    assert (o.loop.period, o.loop.ambient_every, o.loop.watchdog) == (0.0, 10, 1.0)
    assert o.sensors.profile == "auto"
    assert o.forward_speed_mm_s() == 40.0


def test_an_empty_file_and_a_file_of_comments_give_the_defaults():
    assert parse_options("") == Options()
    assert parse_options("# nothing here\n\n[motor]\n") == Options()


def test_missing_keys_keep_their_defaults():
    o = parse_options("[motor]\nspeed_limit = 30\n[link]\nbaud = 38400\n")
    assert o == Options().replace(motor=MotorOptions(speed_limit=30),
                                  link=LinkOptions(baud=38400))


def test_dotted_keys_and_inline_tables_work_too():
    o = parse_options('link.baud = 19200\nmotor = { speed_limit = 5, forward_speed = 30 }\n')
    assert o.link.baud == 19200 and o.motor.speed_limit == 5
    assert o.forward_speed_mm_s() == 30.0


# --- round trips --------------------------------------------------------------------------

def test_a_dumped_file_reads_back_equal():
    assert parse_options(dump_options(Options())) == Options()
    changed = Options(
        names=DEFAULT_NAMES.with_value("v", "cruise", 75).with_value("ir", "close", 45),
        motor=MotorOptions(speed_limit=40, forward_speed="cruise"),
        goal=GoalOptions(distance_tolerance=2.5, heading_tolerance=180),
        robot=RobotOptions(model="khepera2", wheel_base=52, body_radius=30.25),
        link=LinkOptions(baud=115200, timeout=0.05, retries=0, terminator="CRLF"),
        loop=LoopOptions(period=0.01, ambient_every=0, watchdog=60),
        sensors=SensorOptions(profile="C:\\profiles\\lab \"A\".toml"))
    assert parse_options(dump_options(changed)) == changed


def test_the_dumped_file_explains_each_key():
    text = dump_options(Options())
    assert "# allowed: 1..127 (pulses per 10 ms); default 20\nspeed_limit = 20\n" in text
    assert "# allowed: 0, 9600, 19200, 38400, 57600, 115200 (baud); default 0\n" in text
    assert "# allowed: 0, or 0.01..5 (s); default 0.0\nperiod = 0.0\n" in text
    assert '# allowed: a name from [names.v], or 0..1000 (mm/s); default "slow"\n' in text
    assert "[names.v]  # speeds, mm/s\nstop = 0\nslow = 40\nfast = 100\n" in text


finite = {"allow_nan": False, "allow_infinity": False}
options_strategy = st.builds(
    Options,
    names=st.dictionaries(st.sampled_from(["cruise", "slow", "creep"]),
                          st.integers(0, 200), max_size=3).map(
        lambda extra: DEFAULT_NAMES.merged({"v": extra})),
    motor=st.builds(MotorOptions, speed_limit=st.integers(1, 127),
                    forward_speed=st.one_of(st.sampled_from(["stop", "slow", "fast"]),
                                            st.floats(0, 1000, **finite))),
    goal=st.builds(GoalOptions, distance_tolerance=st.floats(0.001, 1e6, **finite),
                   heading_tolerance=st.floats(0.001, 180, **finite)),
    robot=st.builds(RobotOptions, wheel_base=st.floats(40, 70), body_radius=st.floats(25, 40)),
    link=st.builds(LinkOptions, baud=st.sampled_from([0, 9600, 19200, 38400]),
                   timeout=st.floats(0.05, 10), retries=st.integers(0, 10),
                   terminator=st.sampled_from(["LF", "CR", "CRLF"])),
    loop=st.builds(LoopOptions, period=st.one_of(st.just(0.0), st.floats(0.01, 5)),
                   ambient_every=st.integers(0, 1000), watchdog=st.floats(0.1, 60)),
    sensors=st.builds(SensorOptions, profile=st.one_of(
        st.sampled_from(["auto", "darkness", "daylight"]),
        # a path: not blank, no NUL, none of the control characters an escape typed in
        # double quotes gives (\n, \t, \r, \b, \f: refused as a Windows path gone wrong)
        st.text(min_size=1).filter(lambda s: s.strip() and not set(s) & set("\0\n\t\r\b\f")))),
)


@given(options_strategy)
@settings(max_examples=150)
def test_any_options_read_back_equal(options):
    assert parse_options(dump_options(options)) == options


# --- values out of range, of the wrong kind, unknown --------------------------------------

RANGE_ERRORS = [
    ("motor", "speed_limit", "300",
     "motor.speed_limit: 300 is outside the allowed range 1..127 (pulses per 10 ms)"),
    ("motor", "speed_limit", "0",
     "motor.speed_limit: 0 is outside the allowed range 1..127 (pulses per 10 ms)"),
    ("motor", "speed_limit", "20.5",
     "motor.speed_limit: expected a whole number 1..127 (pulses per 10 ms), got 20.5"),
    ("motor", "forward_speed", "1500",
     "motor.forward_speed: 1500 is outside the allowed range 0..1000 (mm/s)"),
    ("motor", "forward_speed", "true",
     "motor.forward_speed: expected a named speed or a number 0..1000 (mm/s), got true"),
    ("goal", "distance_tolerance", "0",
     "goal.distance_tolerance: 0 is outside the allowed range more than 0 (mm)"),
    ("goal", "heading_tolerance", "180.5",
     "goal.heading_tolerance: 180.5 is outside the allowed range more than 0, at most 180 "
     "(degrees)"),
    ("goal", "heading_tolerance", "-1",
     "goal.heading_tolerance: -1 is outside the allowed range more than 0, at most 180 "
     "(degrees)"),
    ("robot", "wheel_base", "39.9",
     "robot.wheel_base: 39.9 is outside the allowed range 0, or 40..70 (mm)"),
    ("robot", "body_radius", '"big"',
     'robot.body_radius: expected a number 0, or 25..40 (mm), got "big"'),
    ("link", "baud", "9601",
     "link.baud: 9601 is not an allowed value (did you mean 9600?); allowed: 0, 9600, 19200, "
     "38400, 57600, 115200 (baud)"),
    ("link", "baud", "14400",
     "link.baud: 14400 is not an allowed value; allowed: 0, 9600, 19200, 38400, 57600, 115200 "
     "(baud)"),
    ("link", "timeout", "nan",
     "link.timeout: expected a number 0.05..10 (s), got nan"),
    ("link", "timeout", "0.01",
     "link.timeout: 0.01 is outside the allowed range 0.05..10 (s)"),
    ("link", "retries", "11", "link.retries: 11 is outside the allowed range 0..10"),
    ("link", "terminator", '"lf"',
     'link.terminator: "lf" is not an allowed value (did you mean "LF"?); allowed: "LF", '
     '"CR", "CRLF"'),
    ("loop", "period", "0.005",
     "loop.period: 0.005 is outside the allowed range 0, or 0.01..5 (s)"),
    ("loop", "period", "6", "loop.period: 6 is outside the allowed range 0, or 0.01..5 (s)"),
    ("loop", "ambient_every", "-1",
     "loop.ambient_every: -1 is outside the allowed range 0..1000 (ticks)"),
    ("loop", "watchdog", "0.05", "loop.watchdog: 0.05 is outside the allowed range 0.1..60 (s)"),
    ("sensors", "profile", '""',
     'sensors.profile: expected "auto", "darkness", "daylight" or the path of a profile '
     'file, got ""'),
    ("sensors", "profile", "3",
     'sensors.profile: expected "auto", "darkness", "daylight" or the path of a profile '
     'file, got 3'),
]


@pytest.mark.parametrize(("table", "key", "value", "message"), RANGE_ERRORS)
def test_a_bad_value_is_refused_naming_its_position_and_the_allowed_range(table, key, value,
                                                                          message):
    text = f"# my options\n[{table}]\n{key} = {value}\n"
    column = len(key) + 4
    assert problems(text) == [f"opts.toml:3:{column}: {message}"]


@pytest.mark.parametrize(("table", "key", "value", "message"), RANGE_ERRORS)
def test_options_made_in_code_are_checked_with_the_same_words(table, key, value, message):
    import tomllib

    section = {"motor": MotorOptions, "goal": GoalOptions, "robot": RobotOptions,
               "link": LinkOptions, "loop": LoopOptions, "sensors": SensorOptions}[table]
    parsed = tomllib.loads(f"v = {value}")["v"]
    with pytest.raises(OptionsError) as caught:
        section(**{key: parsed})
    assert caught.value.problems == (message,)


def test_the_example_of_the_brief_reads_as_promised():
    text = '[motor]\nforward_speed = "slow"\nspeed_limit = 300\n'
    assert problems(text) == ["opts.toml:3:15: motor.speed_limit: 300 is outside the allowed "
                              "range 1..127 (pulses per 10 ms)"]


UNKNOWN = [
    ("[motor]\nsped_limit = 3\n",
     "opts.toml:2:1: motor.sped_limit: unknown key (did you mean speed_limit?); the keys of "
     "[motor] are speed_limit, forward_speed"),
    ("[motor]\nbaud = 9600\n",
     "opts.toml:2:1: motor.baud: unknown key (did you mean link.baud?); the keys of [motor] "
     "are speed_limit, forward_speed"),
    ("[moter]\nspeed_limit = 3\n",
     "opts.toml:1:2: moter: unknown table (did you mean motor?); the tables are names, motor, "
     "goal, robot, link, loop, sensors, map, explore"),
    ("[colours]\n",
     "opts.toml:1:2: colours: unknown table; the tables are names, motor, goal, robot, link, "
     "loop, sensors, map, explore"),
    ("speed_limit = 3\n",
     "opts.toml:1:1: speed_limit: unknown key at the top level (did you mean "
     "motor.speed_limit?); keys belong in the tables names, motor, goal, robot, link, loop, "
     "sensors, map, explore"),
    ("motor = 5\n", "opts.toml:1:9: motor: expected a table [motor], got 5"),
    ("[link]\n\"bad key\" = 1\n",
     'opts.toml:2:1: link."bad key": unknown key; the keys of [link] are baud, timeout, '
     "retries, terminator"),
]


@pytest.mark.parametrize(("text", "message"), UNKNOWN)
def test_unknown_tables_and_keys_are_refused_with_a_suggestion(text, message):
    assert problems(text) == [message]


def test_every_problem_is_reported_at_once_in_file_order():
    text = ("[names.ir]\nclose = \"x\"\n"
            "[link]\nbaud = 1\nretries = 99\n"
            "[motor]\nspeed_limit = 0\n")
    assert problems(text) == [
        "opts.toml:2:9: names.ir.close: the value must be a number (in mm)",
        "opts.toml:4:8: link.baud: 1 is not an allowed value; allowed: 0, 9600, 19200, 38400, "
        "57600, 115200 (baud)",
        "opts.toml:5:11: link.retries: 99 is outside the allowed range 0..10",
        "opts.toml:7:15: motor.speed_limit: 0 is outside the allowed range 1..127 "
        "(pulses per 10 ms)",
    ]


def test_a_toml_syntax_error_names_its_position():
    assert problems("[motor]\nspeed_limit = = 3\n") == [
        "opts.toml:2:15: Invalid value (TOML syntax)"]


# --- named values and the forward speed ---------------------------------------------------

def test_the_names_part_changes_and_adds_named_values():
    o = parse_options('[names.v]\nfast = 120\ncruise = 70\n[names.ir]\nclose = 45\n'
                      '[motor]\nforward_speed = "cruise"\n')
    assert o.names.value("v", "fast") == 120 and o.names.value("v", "cruise") == 70
    assert o.names.value("ir", "close") == 45 and o.names.value("ir", "far") == 60
    assert o.forward_speed_mm_s() == 70.0


def test_a_forward_speed_name_must_be_a_named_speed():
    assert problems('[motor]\nforward_speed = "fsat"\n') == [
        'opts.toml:2:17: motor.forward_speed: "fsat" is not a named speed (did you mean '
        '"fast"?); the named speeds are stop, slow, fast, or give a number in mm/s']
    assert problems('[motor]\nforward_speed = "45"\n') == [
        'opts.toml:2:17: motor.forward_speed: "45" is not a named speed; write numbers '
        "without quotes"]
    assert problems('[names.v]\nback = -40\n[motor]\nforward_speed = "back"\n') == [
        'opts.toml:4:17: motor.forward_speed: "back" means -40 mm/s, outside the allowed '
        "range 0..1000 (mm/s)"]


def test_a_forward_speed_name_is_checked_against_the_names_in_code_too():
    with pytest.raises(OptionsError, match='"cruise" is not a named speed'):
        Options(motor=MotorOptions(forward_speed="cruise"))
    names = DEFAULT_NAMES.with_value("v", "cruise", 70)
    o = Options(names=names, motor=MotorOptions(forward_speed="cruise"))
    assert o.forward_speed_mm_s() == 70.0
    with pytest.raises(OptionsError, match='"cruise" is not a named speed'):
        o.replace(names=DEFAULT_NAMES)


def test_replace_returns_checked_copies():
    o = Options()
    faster = o.replace(motor=o.motor.replace(speed_limit=60))
    assert faster.motor.speed_limit == 60 and o.motor.speed_limit == 20
    with pytest.raises(OptionsError, match="motor.speed_limit: 128 is outside"):
        o.motor.replace(speed_limit=128)
    with pytest.raises(OptionsError, match="link: expected LinkOptions"):
        o.replace(link=MotorOptions())
    with pytest.raises(Exception):
        o.motor.speed_limit = 3  # type: ignore[misc]


# --- files --------------------------------------------------------------------------------

def test_load_reads_a_file_and_names_it_in_errors(tmp_path):
    path = tmp_path / "opts.toml"
    path.write_text("[link]\nbaud = 38400\n", encoding="utf-8")
    assert load_options(path).link.baud == 38400
    path.write_text("[link]\nbaud = 1\n", encoding="utf-8")
    with pytest.raises(OptionsError, match=rf"^{path}:2:8: link.baud: 1 is not"):
        load_options(path)


def test_load_reports_a_missing_or_binary_file(tmp_path):
    missing = tmp_path / "none.toml"
    with pytest.raises(OptionsError) as caught:
        load_options(missing)
    assert caught.value.problems == (
        f"{missing}: cannot read the options file (No such file or directory)",)
    assert load_options(missing, missing_ok=True) == Options()
    binary = tmp_path / "latin1.toml"
    binary.write_bytes(b'[sensors]\nprofile = "caf\xe9"\n')
    with pytest.raises(OptionsError, match=r"latin1\.toml:2:15: the file is not UTF-8 text "
                       r"\(byte 0xE9 cannot be read\): save it as plain UTF-8 text"):
        load_options(binary)


def test_a_byte_order_mark_is_accepted(tmp_path):
    path = tmp_path / "bom.toml"
    path.write_bytes("\ufeff[motor]\nspeed_limit = 7\n".encode("utf-8"))
    assert load_options(path).motor.speed_limit == 7


def test_save_creates_the_folder_and_writes_what_loads_back(tmp_path):
    path = tmp_path / "new" / "folder" / "options.toml"
    o = Options(link=LinkOptions(baud=19200))
    save_options(path, o)
    assert load_options(path) == o


def test_a_failed_save_leaves_the_old_file_intact(tmp_path, monkeypatch):
    path = tmp_path / "options.toml"
    save_options(path, Options())
    before = path.read_bytes()

    def broken_replace(src, dst):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(os, "replace", broken_replace)
    with pytest.raises(OSError, match="No space left"):
        save_options(path, Options(link=LinkOptions(baud=19200)))
    assert path.read_bytes() == before
    assert [p.name for p in tmp_path.iterdir()] == ["options.toml"]  # no temporary left


def test_the_default_path_honours_xdg_config_home(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_CONFIG_HOME", str(tmp_path / "cfg"))
    assert default_options_path(windows=False) == tmp_path / "cfg" / "exmor" / "options.toml"
    monkeypatch.delenv("XDG_CONFIG_HOME")
    monkeypatch.setenv("HOME", str(tmp_path / "home"))
    assert default_options_path(windows=False) == (
        tmp_path / "home" / ".config" / "exmor" / "options.toml")
    monkeypatch.setenv("XDG_CONFIG_HOME", "relative/path")  # the XDG spec says: ignore it
    assert default_options_path(windows=False) == (
        tmp_path / "home" / ".config" / "exmor" / "options.toml")


def test_the_default_path_on_windows_is_under_appdata():
    path = default_options_path(environ={"APPDATA": "C:/Users/ann/AppData/Roaming"},
                                windows=True)
    assert path == Path("C:/Users/ann/AppData/Roaming") / "exmor" / "options.toml"


# --- the calibration profile --------------------------------------------------------------

def test_a_builtin_profile_is_resolved_by_its_light():
    assert resolve_profile(Options(sensors=SensorOptions(profile="darkness"))) == \
        builtin_profile("darkness")
    daylight = Options(sensors=SensorOptions(profile="daylight"))
    assert resolve_profile(daylight, "/anywhere/options.toml") == builtin_profile("daylight")


def test_auto_is_the_profile_of_the_twins_light_and_darkness_on_a_robot():
    assert resolve_profile(Options(), light="daylight") == builtin_profile("daylight")
    assert resolve_profile(Options(), light="darkness") == builtin_profile("darkness")
    assert resolve_profile(Options()) == builtin_profile("darkness")  # a robot: not known
    epuck = Options(robot=RobotOptions(model="epuck"))
    assert resolve_profile(epuck, light="daylight") == builtin_profile("daylight", "epuck")


def test_a_profile_path_is_resolved_relative_to_the_options_file(tmp_path):
    (tmp_path / "profiles").mkdir()
    mine = builtin_profile("daylight")
    save_profile(tmp_path / "profiles" / "lab.toml", mine)
    options_path = tmp_path / "options.toml"
    options_path.write_text('[sensors]\nprofile = "profiles/lab.toml"\n', encoding="utf-8")
    assert resolve_profile(load_options(options_path), options_path) == mine
    absolute = Options(sensors=SensorOptions(profile=str(tmp_path / "profiles" / "lab.toml")))
    assert resolve_profile(absolute) == mine


def test_a_profile_measured_on_another_robot_is_refused_naming_both(tmp_path):
    path = tmp_path / "lab.toml"
    save_profile(path, builtin_profile("darkness"))  # a Khepera I's
    options = Options(sensors=SensorOptions(profile=str(path)),
                      robot=RobotOptions(model="epuck"))
    with pytest.raises(CalibrationError) as err:
        resolve_profile(options)
    assert str(err.value) == (
        f'{path}: this calibration was measured on the robot "khepera1", but the run drives '
        '"epuck" (e-puck); measure one on it (exmor calibrate --robot epuck), or, if it truly '
        'is that robot\'s, write robot = "epuck" in the file')
    # the same file serves the Khepera I it was measured on
    assert resolve_profile(options.replace(robot=RobotOptions())).robot == "khepera1"


def test_a_missing_profile_file_is_a_calibration_error_naming_it(tmp_path):
    options = Options(sensors=SensorOptions(profile="gone.toml"))
    with pytest.raises(CalibrationError, match=r"gone\.toml: cannot read the calibration"):
        resolve_profile(options, tmp_path / "options.toml")


# --- robustness ---------------------------------------------------------------------------

@given(st.text(max_size=300))
@settings(max_examples=300)
def test_any_text_gives_options_or_an_options_error(text):
    try:
        assert isinstance(parse_options(text, "any.toml"), Options)
    except OptionsError as exc:
        assert exc.problems and all(isinstance(p, str) for p in exc.problems)


LINES = ["[motor]", "[link]", "[loop]", "[goal]", "[robot]", "[sensors]", "[names.v]",
         "[names]", "[names.ir]", "[moter]", "[[motor]]", "speed_limit = 30",
         "speed_limit = 300", 'forward_speed = "fast"', 'forward_speed = "zoom"',
         "forward_speed = 1e400", "baud = 19200", "baud = 9600.0", 'terminator = "CR"',
         "timeout = inf", "period = 0", "fast = 120", "fast = -5", 'close = "x"', "v = 3",
         "profile = 3", 'profile = "daylight"', "when = 1979-05-27T07:32:00Z",
         "motor.speed_limit = 5", "names = 4", "x = [1, [2, {a = 3}]]", '"quoted.key" = 1',
         "link = { baud = 38400 }", "retries = true", "[names.v.deeper]"]


@given(st.lists(st.sampled_from(LINES), max_size=12))
@settings(max_examples=400)
def test_any_mix_of_plausible_lines_gives_options_or_an_options_error(lines):
    try:
        options = parse_options("\n".join(lines), "any.toml")
    except OptionsError:
        return
    assert parse_options(dump_options(options)) == options
    assert math.isfinite(options.forward_speed_mm_s())


def test_the_map_table_is_read_checked_and_written_back(tmp_path):
    options = parse_options("[map]\nmethod = \"log-odds\"\ncell = 2.5\nsensors = [0, 5]\n",
                            "opts.toml")
    assert options.map.method == "log-odds" and options.map.sensors == (0, 5)
    assert parse_options(dump_options(options), "again.toml") == options
    assert problems("[map]\nsensors = [0, 8]\n") == [
        "opts.toml:2:11: map.sensors: expected a list of distinct sensor numbers 0..7, at "
        "least one, got [0, 8]"]
    assert problems("[map]\nsensors = []\n")[0].startswith("opts.toml:2:11: map.sensors:")
    assert "did you mean \"elfes\"" in problems("[map]\nmethod = \"elfs\"\n")[0]


def test_exmor_run_maps_with_the_options_files_settings_unless_flags_say_otherwise(tmp_path):
    import json
    import subprocess
    import sys

    from tests.conftest import ROOT

    opts = tmp_path / "o.toml"
    opts.write_text("[map]\nmethod = \"log-odds\"\ncell = 10\n")
    def run(*flags):
        out = subprocess.run([sys.executable, "-m", "exmor", "run", "--level", "map",
                              "--max-time", "3", "--json", "--options", str(opts), *flags],
                             capture_output=True, text=True, cwd=ROOT, timeout=120)
        assert out.returncode == 0, out.stderr
        return json.loads(out.stdout)["map"]
    from_file = run()
    assert from_file["method"] == "log-odds" and from_file["cell"] == 10
    flagged = run("--map", "elfes", "--cell", "5")
    assert flagged["method"] == "elfes" and flagged["cell"] == 5


def test_a_profile_path_whose_backslash_became_an_escape_is_refused_with_the_way_to_write_it(
        tmp_path):
    # "calib\new.toml" in double quotes is valid TOML: calib, a line feed, ew.toml
    path = tmp_path / "class.toml"
    path.write_text('[sensors]\nprofile = "calib\\new.toml"\n', encoding="utf-8")
    with pytest.raises(OptionsError) as caught:
        load_options(path)
    assert caught.value.problems == (
        f"{path}:2:11: sensors.profile: the path \"calib\\new.toml\" holds a control "
        "character, an escape such as \\n or \\t in double quotes: write a Windows path in "
        "single quotes ('C:\\kurs\\cal.toml'), where a backslash is a backslash, or with "
        "forward slashes (\"C:/kurs/cal.toml\")",)
