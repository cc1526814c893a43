"""`exmor check`: what a student sees on the command line, and the exit status."""

from __future__ import annotations

import argparse
import io

import pytest

from exmor.commands.check import add_parser as add_check_parser, run_check

from tests.conftest import ROOT

from .golden import EXAMPLES


def run(argv: list[str], *, tty: bool = False, monkeypatch=None) -> tuple[int, str, str]:
    parser = argparse.ArgumentParser(prog="exmor")
    add_check_parser(parser.add_subparsers(dest="command"))
    args = parser.parse_args(["check", *argv])
    out, err = (_Tty() if tty else io.StringIO()), io.StringIO()
    code = args.func(args, out=out, err=err)
    assert args.func is run_check
    return code, out.getvalue(), err.getvalue()


class _Tty(io.StringIO):
    def isatty(self) -> bool:
        return True


@pytest.fixture
def rules(tmp_path):
    def write(name: str, text: str) -> str:
        path = tmp_path / name
        path.write_text(text, encoding="utf-8")
        return str(path)

    return write


def test_a_folder_or_a_pattern_checks_every_controller_file_in_it(rules, tmp_path):
    rules("a.rules", "0: ir0<far; v=0, phi=l_slow; v=fast, phi=0\n")
    (tmp_path / "b").mkdir()
    (tmp_path / "b" / "b.rules").write_text("0: ir0<far; v=0, phi=l_slow; v=fast, phi=0\n")
    rules("notes.txt", "not a controller\n")
    for argument in (str(tmp_path), str(tmp_path / "*"), str(tmp_path / "**" / "*.rules")):
        code, out, _ = run([argument])
        assert code == 0
        assert out.splitlines() == [f"{tmp_path / 'a.rules'}: ok, 1 rule",
                                    f"{tmp_path / 'b' / 'b.rules'}: ok, 1 rule"]
    code, out, _ = run([str(tmp_path / "*.fcl"), str(tmp_path / "a.rules")])
    assert code == 1  # a pattern that matches nothing is an error, the rest is checked
    assert out.splitlines() == [
        f"{tmp_path / '*.fcl'}: error: no .rules or .fcl file matches this pattern",
        f"{tmp_path / 'a.rules'}: ok, 1 rule"]
    (tmp_path / "empty").mkdir()
    assert run([str(tmp_path / "empty")])[:2] == (
        1, f"{tmp_path / 'empty'}: error: no .rules or .fcl file in this folder\n")


def test_a_controller_notepad_saved_with_txt_is_checked_in_its_own_language(rules, tmp_path):
    # Notepad adds .txt and Windows hides it: anna.rules.txt, bert.fcl.txt in a class folder
    rules("anna.rules.txt", "0: ir0<far; v=0, phi=l_slow; v=fast, phi=0\n")
    rules("bert.fcl.txt", (ROOT / "examples" / "fuzzy" / "avoid.fcl").read_text())
    rules("notes.txt", "not a controller\n")
    code, out, _ = run([str(tmp_path)])
    assert code == 0
    assert out.splitlines() == [f"{tmp_path / 'anna.rules.txt'}: ok, 1 rule",
                                f"{tmp_path / 'bert.fcl.txt'}: ok, 4 rules (level avoid, "
                                "from its header)"]
    code, out, _ = run([str(tmp_path / "anna.rules")])  # as the student sees it named
    assert code == 1 and out == (
        f"{tmp_path / 'anna.rules'}: error: cannot read the file (No such file or directory; "
        "there is anna.rules.txt: an editor added .txt, rename it anna.rules)\n")


def test_a_clean_file_exits_0_and_says_ok(rules):
    path = rules("a.rules", "0: ir0<close; v=0, phi=r_fast; v=fast\n")
    assert run([path]) == (0, f"{path}: ok, 1 rule\n", "")


def test_errors_exit_1_and_every_problem_is_listed(rules):
    path = rules("bad.rules", "0: ir0=>far; v=fastt\n1 ir1<far; v=0\n")
    code, out, _ = run([path])
    assert code == 1
    assert out == (f"{path}:1:7: error: unknown operator `=>` (did you mean `>=`?)\n"
                   f"{path}:1:16: error: unknown named value `fastt` (did you mean `fast`?)\n"
                   f"{path}:2:3: error: expected `:` after the rule number 1\n"
                   f"{path}: 3 errors\n")


def test_warnings_alone_exit_0(rules):
    path = rules("w.rules", "0: ir0<far; v=0; v=1\n3: ir1<far; v=2\n")
    code, out, _ = run([path])
    assert code == 0
    assert out.splitlines()[-1] == f"{path}: 2 rules, 1 warning"


def test_several_files_are_all_checked_and_one_bad_file_fails_the_run(rules):
    good = rules("good.rules", "0: ir0<far; v=0\n")
    bad = rules("bad.rules", "0: ir9<far; v=0\n")
    code, out, _ = run([bad, good])
    assert code == 1
    assert out.splitlines() == [f"{bad}:1:4: error: there is no sensor `ir9` (sensors are "
                                "`ir0`..`ir7`)", f"{bad}: 1 error", f"{good}: ok, 1 rule"]


def test_the_level_option_refuses_goal_variables_where_there_is_no_goal(rules):
    path = rules("g.rules", "0: rho<near; v=0\n")
    assert run([path])[0] == 0
    assert run(["--level", "goal", path])[0] == 0
    code, out, _ = run(["--level", "forward", path])
    assert code == 1 and "level `forward` has no goal" in out


def test_an_unknown_level_is_a_usage_error(rules, capsys):
    with pytest.raises(SystemExit) as caught:
        run(["--level", "fly", rules("a.rules", "0: ir0<far; v=0\n")])
    assert caught.value.code == 2
    assert "invalid choice: 'fly'" in capsys.readouterr().err


def test_format_prints_the_canonical_text_only(rules):
    path = rules("m.rules", "// keep me\n0:ir0<far;phi=r_slow,v=0;#1 // and me\n1:ir1<far;v=fast\n")
    assert run(["--format", path]) == (
        0, "// keep me\n0: ir0<far; v=0, phi=r_slow; #1  // and me\n1: ir1<far; v=fast\n", "")


def test_format_of_a_file_with_errors_prints_nothing_but_the_diagnostics(rules):
    path = rules("e.rules", "0: ir0<far v=0\n")
    code, out, err = run(["--format", path])
    assert (code, out) == (1, "")
    assert err == f"{path}:1:12: error: expected `;` after the condition (tests are joined " \
                  "with `,`; the condition ends with `;`, then comes what to do)\n"


def test_format_of_several_files_names_each(rules):
    a, b = rules("a.rules", "0: ir0<far; v=0\n"), rules("b.rules", "0: ir1<far; v=1\n")
    _, out, _ = run(["--format", a, b])
    assert out == f"==> {a} <==\n0: ir0<far; v=0\n==> {b} <==\n0: ir1<far; v=1\n"


def test_names_from_an_options_file_are_used(rules, tmp_path):
    options = tmp_path / "options.toml"
    options.write_text("[names.v]\ncrawl = 10\n", encoding="utf-8")
    path = rules("c.rules", "0: ir0<far; v=crawl\n")
    assert run([path])[0] == 1
    assert run(["--names", str(options), path]) == (0, f"{path}: ok, 1 rule\n", "")


def test_a_bad_options_file_is_reported_and_fails(rules, tmp_path):
    options = tmp_path / "options.toml"
    options.write_text("[names.ir]\nclose = 'near'\n", encoding="utf-8")
    code, out, _ = run(["--names", str(options), rules("a.rules", "0: ir0<far; v=0\n")])
    assert code == 1
    assert out == f"{options}:2:9: error: names.ir.close: the value must be a number (in mm)\n"


def test_an_options_file_that_run_refuses_fails_the_check_too(rules, tmp_path):
    # its named values right, a speed_limit of 0 was "ok" here and refused by `run`
    options = tmp_path / "options.toml"
    options.write_text("[names.v]\ncrawl = 10\n[motor]\nspeed_limit = 0\n", encoding="utf-8")
    path = rules("c.rules", "0: ir0<far; v=crawl\n")
    code, out, _ = run(["--names", str(options), path])
    assert code == 1
    assert out == (f"{options}:4:15: error: motor.speed_limit: 0 is outside the allowed range "
                   f"1..127 (pulses per 10 ms)\n{path}: ok, 1 rule\n")


def test_a_missing_file_is_an_error(tmp_path):
    missing = tmp_path / "nope.rules"
    code, out, _ = run([str(missing)])
    assert code == 1
    assert out == f"{missing}: error: cannot read the file (No such file or directory)\n"


def test_on_a_terminal_the_line_and_a_caret_are_shown(rules, monkeypatch):
    monkeypatch.setenv("NO_COLOR", "1")
    path = rules("t.rules", "0: ir0=>far; v=0\n")
    code, out, _ = run([path], tty=True)
    assert code == 1
    assert out.splitlines()[:3] == [
        f"{path}:1:7: error: unknown operator `=>` (did you mean `>=`?)",
        "    1 | 0: ir0=>far; v=0",
        "      |       ^~",
    ]


def test_colour_only_on_a_terminal(rules, monkeypatch):
    monkeypatch.delenv("NO_COLOR", raising=False)
    path = rules("t.rules", "0: ir9<far; v=0\n")
    assert "\x1b[" in run([path], tty=True)[1]
    assert "\x1b[" not in run([path])[1]


def test_all_examples_check_clean_from_the_command_line():
    paths = sorted(str(p) for p in EXAMPLES.glob("*.rules"))
    code, out, _ = run(paths)
    assert code == 0 and out.count(": ok, ") == len(paths)
