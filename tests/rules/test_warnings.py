"""Warnings: files that run but do not do what they say (contradicting named values,
outcomes beyond the wheels, tests that never hold, a header naming no level)."""

from __future__ import annotations

import pytest

from exmor.language import DEFAULT_NAMES, WARNING
from exmor.language.limits import OutputLimits
from exmor.language.name_order import name_contradictions
from exmor.rules import compile_rules
from exmor.session.options import Options, RobotOptions

from .golden import EXAMPLES
from .test_check_command import rules, run  # noqa: F401  (the fixture)


def _warnings(text: str, **kwargs) -> list[str]:
    result = compile_rules(text, "t.rules", **kwargs)
    assert result.ok, result.diagnostics
    return [d.render() for d in result.diagnostics if d.severity == WARNING]


def test_the_default_named_values_contradict_nothing():
    assert name_contradictions(DEFAULT_NAMES) == []


@pytest.mark.parametrize("category,name,value,expected", [
    ("ir", "near", 80, "`near` is 80 mm but `close` is 50 mm"),
    ("v", "slow", 120, "`slow` is 120 mm/s but `fast` is 100 mm/s"),
    ("phi", "r_slow", -30, "`straight` is 0 deg/s but `r_slow` is -30 deg/s"),
    ("angle", "pos_big", 3, "`pos_small` is 5 deg but `pos_big` is 3 deg"),
    ("light", "dark", 50, "`dim` is 300 but `dark` is 50"),
    ("v", "stop", 10, "`stop` is 10 mm/s"),
    ("phi", "l_medium", 40, "`l_medium` is 40 deg/s"),
    ("angle", "neg_tiny", 2, "`neg_tiny` is 2 deg"),
])
def test_a_value_that_breaks_its_words_promise_is_found(category, name, value, expected):
    found = name_contradictions(DEFAULT_NAMES.with_value(category, name, value))
    assert [c.message for c in found] == [expected]


def test_contradicting_names_warn_at_their_first_use():
    names = DEFAULT_NAMES.with_value("ir", "near", 80)
    text = "0: ir0<far; #1\n1: ir2<near; v=0, phi=r_slow\n2: ir1<close; #3\n3: ir0<near; v=0\n"
    result = compile_rules(text, "t.rules", names=names)
    assert result.ok  # a warning: the file runs
    assert [d.render() for d in result.warnings if d.code == "name-contradiction"] == [
        "t.rules:2:8: warning: the named values contradict their words: `near` is 80 mm but "
        "`close` is 50 mm (sensor distances should grow touching < near < close < far; "
        "change them in the options, names.ir)"]


def test_contradicting_names_not_used_by_the_file_say_nothing_there():
    names = DEFAULT_NAMES.with_value("v", "slow", 120)
    assert _warnings("0: ir0<near; v=0, phi=r_slow\n", names=names) == []


def test_check_reports_contradicting_names_at_their_key_in_the_options_file(rules, tmp_path):
    options = tmp_path / "options.toml"
    options.write_text("[motor]\nspeed_limit = 20\n\n[names.ir]\nclose = 45\nnear = 80\n")
    path = rules("a.rules", "0: ir0<far; v=0\n")
    code, out, _ = run(["--names", str(options), path])
    assert code == 0
    assert out.splitlines()[0] == (
        f"{options}:6:8: warning: names.ir: `near` is 80 mm but `close` is 45 mm "
        "(sensor distances should grow touching < near < close < far)")


def test_outcomes_beyond_the_wheels_warn_where_they_are_written():
    text = "0: ir0<far; v=9999; #1\n1: ir1<far; phi=-5000; v=fast, phi=r_fast\n"
    assert _warnings(text) == [
        "t.rules:1:13: warning: the wheels drive at most 167 mm/s, not 9999 (motor.speed_limit"
        " is 20 units in the options; the robot drives at 167 mm/s)",
        "t.rules:2:13: warning: the wheels turn the robot on the spot at most 360 deg/s, not "
        "-5000 (motor.speed_limit is 20 units in the options; it turns at -360 deg/s)"]


def test_a_number_beyond_the_wheels_is_quoted_as_written_and_minus_0_is_0():
    # 99999999999999999999 was quoted as 1e+20, and a reversing curve's scaled v as -0
    text = ("0: ir0<far; v=99999999999999999999; #1\n1: ir1<far; v=-0.2, phi=900; #2\n"
            "2: ir2<far; v=0\n")
    assert _warnings(text) == [
        "t.rules:1:13: warning: the wheels drive at most 167 mm/s, not 99999999999999999999 "
        "(motor.speed_limit is 20 units in the options; the robot drives at 167 mm/s)",
        "t.rules:2:13: warning: the wheels cannot drive v=-0.2 and phi=900 at once: the outer "
        "wheel would need 50 units (motor.speed_limit is 20 units in the options; the robot "
        "drives the same curve at 40% of it, v=0, phi=360)"]


def test_a_higher_speed_limit_allows_faster_outcomes(rules, tmp_path):
    assert _warnings("0: ir0<far; v=300\n", limits=OutputLimits(speed_limit=40)) == []
    options = tmp_path / "options.toml"
    options.write_text("[motor]\nspeed_limit = 40\n")
    path = rules("a.rules", "0: ir0<far; v=300; v=400\n")
    code, out, _ = run(["--names", str(options), path])
    assert code == 0 and out.count("warning:") == 1 and "not 400" in out


def test_a_command_split_over_both_outcomes_points_at_the_fix():
    result = compile_rules("0: ir2<far; v=0; phi=r_slow; v=fast\n", "t.rules")
    assert [d.render() for d in result.diagnostics] == [
        "t.rules:1:16: error: a rule has at most two outcomes (join outputs with `,`, not `;`:"
        " `v=0, phi=r_slow`)"]


def test_a_test_that_holds_for_every_number_still_leaves_the_fourth_part_reachable():
    # ir0>=0 fails only when the sensor gives no number (NaN): rule 1 can be reached.
    assert _warnings("0: ir0>=0; v=0; #1\n1: ir1<far; v=slow\n") == []


def test_a_test_after_several_failed_tests_is_not_judged():
    # 0's fourth part means "not both": nothing is known about ir0 there.
    assert _warnings("0: ir0<far, ir1<far; v=0; #1\n1: ir0<far; v=slow\n") == []


def test_a_goal_level_tree_with_many_paths_is_judged_without_false_alarms():
    text = "".join(f"{i}: alpha>{i}; #{i + 1}; #{i + 1}\n" for i in range(40)) + \
           "40: rho<near; v=0; v=fast\n"
    assert _warnings(text, level="goal") == []


def test_check_uses_the_level_of_the_files_header(rules):
    path = rules("a.rules", "// level: avoid\n0: rho<near; v=0\n")
    code, out, _ = run([path])
    assert code == 1
    assert "level `avoid` has no goal" in out
    assert out.splitlines()[-1] == f"{path}: 1 error (level avoid, from its header)"
    assert run(["--level", "goal", path])[0] == 0  # the option wins over the header


def test_a_header_naming_no_level_warns_and_checks_for_every_variable(rules):
    path = rules("a.rules", "// level: gaol\n0: rho<near; v=0\n")
    code, out, _ = run([path])
    assert code == 0
    assert out.splitlines() == [
        f"{path}:1:11: warning: the header names the level `gaol`, which does not exist, so "
        "the file is checked for no level in particular (did you mean `goal`?)",
        f"{path}: 1 rule, 1 warning"]


@pytest.mark.parametrize("path", sorted(EXAMPLES.glob("*.rules")), ids=lambda p: p.name)
def test_the_examples_give_no_warning(path):
    code, out, _ = run([str(path)])
    assert code == 0 and "warning" not in out and "from its header" in out


def test_an_epucks_limits_and_readings_shape_the_warnings():
    epuck = Options(robot=RobotOptions(model="epuck")).output_limits()
    # the e-puck's top speed, 1000 steps/s, is 129 mm/s; its readings go up to 4095
    assert _warnings("0: ir0<far; v=120\n", limits=epuck) == []
    assert _warnings("0: ir0<far; v=200\n", limits=epuck) == [
        "t.rules:1:13: warning: the wheels drive at most 129 mm/s, not 200 (motor.speed_limit"
        " is 20 Khepera I units in the options, 1000 of e-puck's speed units; the robot drives"
        " at 129 mm/s)"]
    assert _warnings("0: raw0>2000; v=0\n", limits=epuck) == []
    assert _warnings("0: raw0>5000; v=0\n", limits=epuck) == [
        "t.rules:1:4: warning: `raw0>5000` can never hold here, so rule 0's third part is "
        "never taken (raw proximity values are 0..4095)"]
    assert _warnings("0: raw0>2000; v=0\n")[0].endswith("(raw proximity values are 0..1023)")


def test_check_warns_with_the_robot_the_options_file_names(rules, tmp_path):
    options = tmp_path / "options.toml"
    options.write_text('[robot]\nmodel = "epuck"\n')
    path = rules("a.rules", "0: ir0<far; v=200\n")
    code, out, _ = run(["--names", str(options), path])
    assert code == 0
    assert "the wheels drive at most 129 mm/s, not 200" in out
