"""`exmor compare` as a teacher meets it with a class's folder: broken files, files of the
same name, files of the wrong level, the CSV files, and what goes to stderr."""

from __future__ import annotations

import csv
import io
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from exmor.session.controller_arguments import InputError, controller_files, expand_arguments
from exmor.session.compare_names import distinct_names
from exmor.session.compare_progress import Progress
from tests.conftest import ROOT

RULES = ROOT / "examples" / "rules"
FUZZY = ROOT / "examples" / "fuzzy"
TYPO = "// level: goal\n0: alpha>pos_smal; v=0, phi=r_fast\n"
QUICK = ("--seeds", "1", "--ideal", "--goals", "300,-200", "--jobs", "1")


def exmor(*args: str, cwd: Path = ROOT) -> subprocess.CompletedProcess:
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    return subprocess.run([sys.executable, "-m", "exmor", *args], capture_output=True,
                          text=True, cwd=cwd, timeout=300, env=env)


def rows(stdout: str) -> list[list[str]]:
    """The table's rows (after the header and the rule, up to the first blank line)."""
    lines = stdout.split("\n\n")[0].splitlines()[2:]
    return [line.split() for line in lines]


@pytest.fixture
def hand_ins(tmp_path: Path) -> Path:
    """A class's folder: two students' goal.rules, one with a typo, and clutter."""
    folder = tmp_path / "hand-ins"
    for student, source in (("student01", RULES / "fig7a_turn_then_go.rules"),
                            ("student02", RULES / "fig8a_move_while_turning.rules")):
        (folder / student).mkdir(parents=True)
        shutil.copy(source, folder / student / "goal.rules")
    (folder / "student03").mkdir()
    (folder / "student03" / "goal.rules").write_text(TYPO)
    (folder / "student01" / ".goal.rules.swp.rules").write_text("editor back-up")
    (folder / ".git").mkdir()
    (folder / ".git" / "old.rules").write_text("not a hand-in")
    (folder / "student02" / "notes.txt").write_text("not a controller")
    return folder


def test_a_broken_file_is_listed_with_its_first_errors_and_the_others_are_ranked(hand_ins):
    out = exmor("compare", str(hand_ins), *QUICK)
    assert out.returncode == 1, out.stderr  # ranked, but not every file compiled
    table = rows(out.stdout)
    assert [row[1] for row in table] == ["student02/goal.rules", "student01/goal.rules",
                                         "student03/goal.rules"]
    assert table[0][0] == "1" and table[1][0] == "2"
    assert table[2][0] == "-" and " ".join(table[2][2:]) == "does not compile"
    broken = hand_ins / "student03" / "goal.rules"
    error = f"{broken}:2:10: error: unknown named value `pos_smal` (did you mean `pos_small`?)"
    notes = out.stdout.split("\n\n", 1)[1]
    assert "student03/goal.rules does not compile:" in notes and error in notes
    assert f"exmor compare: {error}" in out.stderr


def test_every_file_broken_is_bad_input_and_nothing_runs(tmp_path):
    bad = tmp_path / "student.rules"
    bad.write_text(TYPO)
    out = exmor("compare", str(bad), *QUICK)
    assert out.returncode == 2
    assert rows(out.stdout)[0][1:] == ["student.rules", "does", "not", "compile"]
    assert "trials done" not in out.stderr


def test_folders_give_every_controller_file_sorted_with_hidden_ones_skipped(hand_ins):
    (hand_ins / "student10").mkdir()
    shutil.copy(FUZZY / "goal_approach.fcl", hand_ins / "student10" / "fuzzy.FCL")
    found = controller_files(hand_ins)
    assert [p.relative_to(hand_ins).as_posix() for p in found] == [
        "student01/goal.rules", "student02/goal.rules", "student03/goal.rules",
        "student10/fuzzy.FCL"]
    extra = RULES / "goal_smooth.rules"
    # mixed with file arguments, in the order given; a file given twice counts once
    mixed = expand_arguments([extra, hand_ins, hand_ins / "student02" / "goal.rules"])
    assert mixed == [extra, *found]


def test_a_hand_in_linked_to_a_deleted_file_is_listed_not_skipped(hand_ins):
    # skipped, a missing hand-in went unnoticed; listed, its check says why it does not
    # compile. A named pipe is no hand-in, and stays out.
    (hand_ins / "student04").mkdir()
    (hand_ins / "student04" / "goal.rules").symlink_to(hand_ins / "deleted.rules")
    (hand_ins / "student05").mkdir()
    os.mkfifo(hand_ins / "student05" / "goal.rules")
    found = [p.relative_to(hand_ins).as_posix() for p in controller_files(hand_ins)]
    assert found[-1] == "student04/goal.rules" and "student05/goal.rules" not in found
    assert [p.parent.name for p in expand_arguments([hand_ins / "student0[45]/*.rules"])] == [
        "student04"]
    out = exmor("check", str(hand_ins / "student04"))
    assert out.returncode == 1 and out.stdout == (
        f"{hand_ins / 'student04' / 'goal.rules'}: error: cannot read the file (it is a link "
        f"to {hand_ins / 'deleted.rules'}, which is not there)\n")


def test_a_file_that_breaks_the_checker_is_listed_and_costs_the_class_nothing(
        hand_ins, monkeypatch, caplog):
    # one file that made the fuzzy checker raise (a RecursionError) left `compare` with a
    # traceback and no ranking; a fault of ours now shows in that file's row only
    from exmor.session import compare_checks
    from exmor.session.compare_exercise import EXERCISES
    from exmor.session.experiment import Experiment

    def checker(base, role, path):
        if path.parent.name == "student02":
            raise RecursionError("maximum recursion depth exceeded")
        return None

    monkeypatch.setattr(compare_checks, "controller_problem", checker)
    base = Experiment(level="goal")
    checks = [compare_checks.check_file(base, EXERCISES["goal"], path)
              for path in controller_files(hand_ins)]
    assert [check.compiles for check in checks] == [True, False, True]
    assert checks[1].errors == (
        f"{hand_ins / 'student02' / 'goal.rules'}: error: ExmoR could not check this file "
        "(RecursionError: maximum recursion depth exceeded); please report it with the file",)
    assert "Traceback" not in caplog.text  # (only with -v, for the report)
    caplog.set_level("DEBUG")
    compare_checks.check_file(base, EXERCISES["goal"], hand_ins / "student02" / "goal.rules")
    assert "RecursionError" in caplog.text and "Traceback" in caplog.text


def test_trials_stopped_by_an_error_are_told_under_the_table(tmp_path):
    # a controller that passed the check but stopped every run (v=inf) stood in the table
    # as "0/1 -", or for avoid as "no contact 0/1 … collisions 0", and nothing said why
    from exmor.session.compare_checks import FileCheck
    from exmor.session.compare_exercise import EXERCISES
    from exmor.session.compare_ranking import format_table, standings
    from exmor.session.compare_trials import TrialResult

    good, bad = tmp_path / "good.rules", tmp_path / "bad.fcl"
    message = "ValueError in the control loop: a motion command needs finite numbers"
    results = [TrialResult(str(good), "300,0", 1, True, 3.1, 302.0, 0, 2, "goal_reached"),
               TrialResult(str(bad), "300,0", 1, False, 0.1, 0.0, 0, 9, "error", message,
                           reason=message),
               TrialResult(str(bad), "300,0", 2, False, 4.0, 12.0, 0, 9, "timeout")]
    entries = standings([FileCheck(good), FileCheck(bad)], ["good.rules", "bad.fcl"],
                        results, EXERCISES["goal"])
    notes = format_table(entries).split("\n\n", 1)[1]
    assert notes == f"bad.fcl: 1 of 2 trials stopped by an error: {message}"


def test_a_pattern_no_shell_expanded_is_matched_here(hand_ins):
    # cmd and PowerShell hand `hand-ins\*\goal.rules` over as it is typed
    every = expand_arguments([hand_ins / "*" / "goal.rules"])
    assert [p.relative_to(hand_ins).as_posix() for p in every] == [
        "student01/goal.rules", "student02/goal.rules", "student03/goal.rules"]
    # folders among the matches are searched, other files left out
    assert expand_arguments([hand_ins / "student0[12]"]) == every[:2]
    assert expand_arguments([hand_ins / "student0[23]" / "*"]) == every[1:]  # no notes.txt
    for nothing in ("*.fcl", "**/*.txt"):  # notes.txt is no controller file
        with pytest.raises(InputError, match="no .rules or .fcl file matches this pattern"):
            expand_arguments([hand_ins / nothing])
    out = exmor("compare", str(hand_ins / "student0?" / "goal.rules"), *QUICK)
    assert out.returncode == 1, out.stderr  # student03's file does not compile
    assert all(f"student0{n}/goal.rules" in out.stdout for n in (1, 2, 3)), out.stdout


def test_an_argument_that_names_nothing_is_refused_before_any_run(tmp_path):
    (tmp_path / "empty").mkdir()
    with pytest.raises(InputError, match="no .rules or .fcl file in this folder"):
        expand_arguments([tmp_path / "empty"])
    out = exmor("compare", str(tmp_path / "studnet01.rules"), *QUICK)
    assert out.returncode == 2
    assert f"exmor compare: {tmp_path / 'studnet01.rules'}: no such file or folder" in out.stderr


def test_each_entry_is_named_by_the_shortest_path_tail_that_tells_it_apart():
    paths = [Path("/c/student01/goal.rules"), Path("/c/student02/goal.rules"),
             Path("/c/student02/avoid.rules"), Path("/x/a/b/lab.rules"),
             Path("/x/c/b/lab.rules")]
    assert distinct_names(paths) == ["student01/goal.rules", "student02/goal.rules",
                                     "avoid.rules", "a/b/lab.rules", "c/b/lab.rules"]
    assert distinct_names([Path("relative/one.rules")]) == ["one.rules"]


def test_a_header_of_another_level_is_warned_in_the_table_and_on_stderr(tmp_path):
    wrong = tmp_path / "student04"
    wrong.mkdir()
    shutil.copy(RULES / "avoid.rules", wrong / "goal.rules")  # handed in the wrong file
    shutil.copy(FUZZY / "wall_follow_left.fcl", wrong / "goal.fcl")
    out = exmor("compare", str(wrong), str(RULES / "fig7a_turn_then_go.rules"), *QUICK)
    assert out.returncode == 0, out.stderr
    flagged = {row[1]: row[2] == "!" for row in rows(out.stdout)}
    assert flagged == {"goal.rules": True, "goal.fcl": True,
                       "fig7a_turn_then_go.rules": False}
    assert ("! goal.rules: the header says `level: avoid`, but --level goal compares goal "
            "controllers") in out.stdout
    assert (f"exmor compare: {wrong / 'goal.rules'}:2:4: warning: the header says "
            "`level: avoid`") in out.stderr
    assert f"exmor compare: {wrong / 'goal.fcl'}:1:54: warning: the header says " \
           "`level: forward`" in out.stderr


def test_the_csvs_give_partial_credit_why_a_trial_failed_and_a_row_per_student(hand_ins,
                                                                               tmp_path):
    still = hand_ins / "student04" / "goal.rules"
    still.parent.mkdir()
    still.write_text("// level: goal\n0: rho>arrived; v=0, phi=0\n")  # never moves
    trials = tmp_path / "marks" / "trials.csv"
    trials.parent.mkdir()
    out = exmor("compare", str(hand_ins), *QUICK, "--max-time", "15", "--csv", str(trials))
    assert out.returncode == 1, out.stderr
    per_trial = {row["name"]: row for row in csv.DictReader(trials.open())}
    assert set(per_trial) == {"student01/goal.rules", "student02/goal.rules",
                              "student04/goal.rules"}
    reached = per_trial["student01/goal.rules"]
    assert reached["reached"] == "1" and reached["reason"] == ""
    assert float(reached["final_distance"]) <= 15  # within the goal tolerance
    stood = per_trial["student04/goal.rules"]
    assert stood["reached"] == "0" and stood["outcome"] == "time_limit"
    assert float(stood["final_distance"]) == pytest.approx(360.6, abs=1)  # |(300, -200)|
    assert stood["reason"].startswith("the time limit of 15 s was reached, 361 mm from "
                                      "the goal")
    summary = list(csv.DictReader((tmp_path / "marks" / "trials.summary.csv").open()))
    assert [(s["rank"], s["name"], s["status"]) for s in summary] == [
        ("1", "student02/goal.rules", "ranked"), ("2", "student01/goal.rules", "ranked"),
        ("3", "student04/goal.rules", "ranked"), ("", "student03/goal.rules",
                                                  "does not compile")]
    assert summary[2]["reached"] == "0" and summary[2]["trials"] == "1"
    assert summary[3]["errors"].startswith(f"{hand_ins / 'student03' / 'goal.rules'}:2:10:")


def test_an_output_place_that_cannot_be_written_is_refused_before_any_run(tmp_path):
    (tmp_path / "notes").write_text("a file where a folder would be\n")
    (tmp_path / "a folder.csv").mkdir()
    for flag, target, problem in (
            ("--csv", tmp_path / "notes" / "trials.csv", f"{tmp_path / 'notes'} is a file"),
            ("--report", tmp_path / "notes" / "report.html", f"{tmp_path / 'notes'} is a file"),
            ("--csv", tmp_path / "a folder.csv", "is a folder, not a file"),
            ("--logs", tmp_path / "notes", "is a file, not a folder")):
        out = exmor("compare", str(RULES / "fig7a_turn_then_go.rules"), *QUICK, flag,
                    str(target))
        assert out.returncode == 2
        assert f"exmor compare: {flag} {target}: {problem}" in out.stderr, out.stderr
        assert "Traceback" not in out.stderr and "trials done" not in out.stderr


def test_the_csv_and_its_summary_replace_no_other_file(tmp_path):
    # `--csv` takes any name; a rule file given there was replaced by the table of trials
    rules = tmp_path / "goal.rules"
    rules.write_text("// my solution\n0: alpha>pos_small; v=0, phi=r_fast; v=fast, phi=0\n")
    notes = tmp_path / "trials.summary.csv"
    for target, shown, what in ((rules, f"--csv {rules}", "a table of trials"),
                                (notes, f"--csv {tmp_path / 'trials.csv'} (its per-file "
                                        f"summary {notes})", "a summary of files")):
        notes.write_text("my notes on the class\n")
        out = exmor("compare", str(RULES / "fig7a_turn_then_go.rules"), *QUICK, "--csv",
                    str(rules if target == rules else tmp_path / "trials.csv"))
        assert out.returncode == 2
        assert f"exmor compare: {shown}: is not {what}" in out.stderr
        assert "trials done" not in out.stderr
    assert rules.read_text().startswith("// my solution")
    assert notes.read_text() == "my notes on the class\n"
    notes.unlink()
    for _ in range(2):  # its own table and summary are replaced run after run
        out = exmor("compare", str(RULES / "fig7a_turn_then_go.rules"), *QUICK, "--csv",
                    str(tmp_path / "trials.csv"))
        assert out.returncode == 0, out.stderr
    assert (tmp_path / "trials.csv").read_text().startswith("file,goal,seed,")


def test_the_csv_and_its_summary_may_not_be_the_report(tmp_path):
    report = tmp_path / "class.html"
    out = exmor("compare", str(RULES / "fig7a_turn_then_go.rules"), *QUICK, "--csv",
                str(report), "--report", str(report))
    assert out.returncode == 2
    assert (f"--csv {report} and --report {report} are the same file: one would overwrite "
            "the other" in out.stderr)


def test_the_report_replaces_an_earlier_report_but_no_other_page(tmp_path):
    page = tmp_path / "index.html"
    page.write_text("<!DOCTYPE html>\n<html><title>My class page</title></html>\n")
    out = exmor("compare", str(RULES / "fig7a_turn_then_go.rules"), *QUICK, "--report",
                str(page))
    assert out.returncode == 2 and "trials done" not in out.stderr
    assert (f"exmor compare: --report {page}: is not an exmor compare report (it begins "
            "'<!DOCTYPE html>')") in out.stderr
    assert "My class page" in page.read_text()
    report = tmp_path / "class.html"
    for _ in range(2):
        out = exmor("compare", str(RULES / "fig7a_turn_then_go.rules"), *QUICK, "--report",
                    str(report))
        assert out.returncode == 0, out.stderr


def test_missing_output_folders_are_created_as_for_every_output(tmp_path):
    csv_path, report = tmp_path / "marks" / "trials.csv", tmp_path / "hand back" / "class.html"
    out = exmor("compare", str(RULES / "fig7a_turn_then_go.rules"), *QUICK, "--csv",
                str(csv_path), "--report", str(report))
    assert out.returncode == 0, out.stderr
    assert csv_path.exists() and csv_path.with_name("trials.summary.csv").exists()
    assert "<html" in report.read_text()


def test_stderr_in_a_log_file_gets_a_line_per_tenth_and_no_stall_chatter(tmp_path):
    still = tmp_path / "still.rules"
    still.write_text("// level: goal\n0: rho>arrived; v=0, phi=0\n")  # stalls at once
    goals = ["300,-200", "100,-400", "0,-300", "0,200", "200,200"]
    out = exmor("compare", str(still), str(RULES / "fig7a_turn_then_go.rules"),
                "--seeds", "2", "--ideal", "--max-time", "20", "--jobs", "1",
                "--goals", *goals)
    assert out.returncode == 0, out.stderr
    lines = out.stderr.splitlines()
    assert "\r" not in out.stderr
    assert lines == [f"exmor compare: {n}/20 trials done ({5 * n}%)" for n in range(2, 21, 2)]


def test_the_progress_bar_is_drawn_on_a_terminal_only():
    log = io.StringIO()
    bar = Progress(log, 1000)
    for done in range(1001):
        bar.update(done)
    bar.finish()
    assert log.getvalue().count("\n") == 10 and "\r" not in log.getvalue()
    main, other = os.openpty()
    with open(other, "w", closefd=True) as terminal:
        bar = Progress(terminal, 4)
        assert bar.terminal
        for done in range(5):
            bar.update(done)
        bar.finish()
    drawn = b""
    while True:  # the terminal's side delivers in pieces; EIO once all is read
        try:
            piece = os.read(main, 4096)
        except OSError:
            break
        if not piece:
            break
        drawn += piece
    os.close(main)
    drawn = drawn.decode()
    assert drawn.count("\r[") == 5 and drawn.rstrip().endswith("[" + "#" * 30 + "] 4/4")


def test_a_logs_path_that_is_a_file_is_refused_before_any_run(tmp_path):
    taken = tmp_path / "logs"
    taken.write_text("not a folder")
    out = exmor("compare", str(RULES / "fig7a_turn_then_go.rules"), *QUICK, "--logs", str(taken))
    assert out.returncode == 2
    assert f"exmor compare: --logs {taken}: is a file, not a folder" in out.stderr


def test_hand_ins_that_are_one_program_are_noted_whatever_their_comments_and_layout(
        tmp_path):
    folder = tmp_path / "class"
    for student in ("anna", "bert", "carl"):
        (folder / student).mkdir(parents=True)
    shutil.copy(RULES / "fig7a_turn_then_go.rules", folder / "anna" / "goal.rules")
    (folder / "bert" / "goal.rules").write_text(  # anna's rules, other words and numbers
        "// my own solution\n\n10:  alpha > pos_small ; v=0,phi=r_fast;#20\n"
        "20: alpha<neg_small; phi=l_fast, v=0; v=fast, phi=0  // go\n", encoding="utf-8")
    (folder / "carl" / "goal.rules").write_text(  # one speed differs: another program
        "0: alpha>pos_small; v=0, phi=r_fast; #1\n"
        "1: alpha<neg_small; v=0, phi=l_fast; v=slow, phi=0\n", encoding="utf-8")
    shutil.copy(FUZZY / "goal_approach.fcl", folder / "dora.fcl")
    report = tmp_path / "class.html"
    out = exmor("compare", str(folder), *QUICK, "--report", str(report))
    assert out.returncode == 0, out.stderr
    notes = out.stdout.split("\n\n", 1)[1].splitlines()
    assert notes == ["= bert/goal.rules: the same program as anna/goal.rules (one decision "
                     "tree: only comments, layout, rule numbers or the order of assignments "
                     "differ)"]
    assert "the same program as anna/goal.rules" in report.read_text(encoding="utf-8")


def test_a_decision_tree_is_the_same_whatever_the_rules_numbers_but_not_its_tests():
    from exmor.rules import compile_rules
    from exmor.session.compare_checks import decision_tree

    def tree(text: str):
        return decision_tree(compile_rules(text, "x.rules", level="goal").program)

    first = tree("0: alpha>pos_small; v=0, phi=r_fast; #1\n"
                 "1: alpha<neg_small; v=0, phi=l_fast; v=fast, phi=0\n")
    assert first == tree("5: alpha>pos_small; v=0, phi=r_fast; #9\n"
                         "9: alpha<neg_small; phi=l_fast, v=0; v=fast, phi=0\n")
    assert first != tree("0: alpha>pos_small; v=0, phi=r_fast; #1\n"  # another speed
                         "1: alpha<neg_small; v=0, phi=l_fast; v=slow, phi=0\n")
    assert first != tree("0: alpha<neg_small; v=0, phi=l_fast; #1\n"  # tests swapped
                         "1: alpha>pos_small; v=0, phi=r_fast; v=fast, phi=0\n")
