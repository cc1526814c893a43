"""The rule editor: checking as you type, Apply while running, the fired rule."""

from __future__ import annotations

from pathlib import Path

import pytest
from PySide6.QtCore import Qt
from PySide6.QtGui import QTextCursor

from exmor.rules import load_rules
from exmor.session.session import State
from tests.conftest import ROOT
from tests.gui.conftest import RULES, WAIT_MS, run_until

pytestmark = pytest.mark.gui

ALWAYS_RIGHT = "// turn right whatever is seen\n7: v>-10000; v=0, phi=r_slow\n"


def type_at_end(qtbot, editor, text: str) -> None:
    cursor = editor.edit.textCursor()
    cursor.movePosition(QTextCursor.MoveOperation.End)
    editor.edit.setTextCursor(cursor)
    qtbot.keyClicks(editor.edit, text)


def errors(editor):
    return [d for d in editor.diagnostics if d.is_error]


def test_an_error_is_marked_at_its_line_and_column_as_you_type(qtbot, window):
    editor = window.editor
    editor.show_level("avoid")
    editor.edit.setPlainText("0: ir0<far; #1; v=0\n")
    editor.check()
    assert errors(editor)  # rule 1 is missing so far
    type_at_end(qtbot, editor, "1: ir1=>far; v=0")
    qtbot.waitUntil(lambda: errors(editor) and errors(editor)[0].line == 2, timeout=WAIT_MS)
    first = errors(editor)[0]
    assert (first.line, first.col) == (2, 7)
    assert "=>" in first.message
    assert editor.problems.item(0).text().startswith("2:7  error:")
    assert not editor.apply_button.isEnabled()
    underline = [s for s in editor.edit.extraSelections()
                 if s.format.underlineStyle() != s.format.underlineStyle().NoUnderline]
    assert len(underline) >= 1
    cursor = underline[0].cursor
    assert cursor.block().blockNumber() == 1
    assert cursor.selectionStart() - cursor.block().position() == 6  # column 7
    assert "errors" in editor.status.text() or "error" in editor.status.text()


def test_clicking_a_problem_jumps_to_it(qtbot, window):
    editor = window.editor
    editor.edit.setPlainText("0: ir0<far; #1; v=0\n1: ir1<clsoe; v=0\n")
    editor.check()
    (problem,) = editor.diagnostics
    assert (problem.line, problem.col) == (2, 8)
    item = editor.problems.item(0)
    rect = editor.problems.visualItemRect(item)
    qtbot.mouseClick(editor.problems.viewport(), Qt.MouseButton.LeftButton,
                     pos=rect.center())
    cursor = editor.edit.textCursor()
    assert cursor.blockNumber() == 1
    assert cursor.positionInBlock() == 7  # `clsoe` starts at column 8


def test_apply_is_refused_for_a_broken_text(qtbot, window, host):
    run_until(qtbot, host, 5)
    editor = window.editor
    editor.show_level("avoid")
    slot = host.controller("avoid").slot
    program, generation = slot.current, slot.generation
    editor.edit.setPlainText("0: ir0<far; v=fast, v=slow\n")
    editor.check()
    assert not editor.apply_button.isEnabled()
    assert editor.apply() is False
    assert slot.current is program and slot.generation == generation
    # and the core refuses it too, whoever asks
    assert any(d.is_error for d in host.apply_rules("avoid", editor.text, "<x>"))
    assert slot.current is program


def test_apply_swaps_the_program_while_running_and_the_new_rule_fires(qtbot, window, host):
    run_until(qtbot, host, 10)
    editor = window.editor
    editor.show_level("avoid")
    editor.edit.setPlainText(ALWAYS_RIGHT)
    editor.check()
    assert editor.apply_button.isEnabled()
    qtbot.mouseClick(editor.apply_button, Qt.MouseButton.LeftButton)
    qtbot.waitUntil(lambda: host.session.last.level == "avoid"
                    and host.session.last.fired == "7", timeout=WAIT_MS)
    assert host.runner.alive  # swapped between ticks, the run went on
    # the fired rule's line is highlighted
    qtbot.waitUntil(lambda: editor.fired_line == 2, timeout=WAIT_MS)
    backgrounds = [s for s in editor.edit.extraSelections()
                   if s.format.background().color().name() == "#ffec96"]
    assert backgrounds and backgrounds[0].cursor.block().blockNumber() == 1
    assert window.sensors.level_label.text() == "level: avoid"
    assert window.sensors.fired_label.text().startswith("rule: 7")


def test_an_applied_text_survives_a_reset(qtbot, window, host):
    editor = window.editor
    editor.show_level("avoid")
    editor.edit.setPlainText(ALWAYS_RIGHT)
    assert editor.apply()
    host.reset()
    assert len(host.controller("avoid").slot.current.rules) == 1
    run_until(qtbot, host, 3)
    assert host.session.last.fired == "7"


def test_open_save_and_revert(qtbot, window, tmp_path):
    editor = window.editor
    assert editor.open_file(RULES / "wall_follow_left.rules")
    original = editor.text
    target = tmp_path / "mine.rules"
    assert editor.save_to(target)
    assert target.read_text() == original and editor.path == target
    type_at_end(qtbot, editor, "  // a note")
    assert editor.modified and editor.revert_button.isEnabled()
    editor.revert()
    assert editor.text == original and not editor.modified
    assert not list(tmp_path.glob(".mine.rules.*.tmp"))  # atomic: no leftovers


def test_the_shipped_defaults_are_never_overwritten(qtbot, window, monkeypatch, tmp_path):
    editor = window.editor
    editor.show_level("avoid")
    assert "shipped" in editor.file_label.text()
    asked = []
    monkeypatch.setattr(type(editor), "_ask_save_as", lambda self: asked.append(1) or False)
    assert editor.save() is False and asked == [1]


def test_choosing_a_rule_file_for_a_level_swaps_it_live(qtbot, window, host):
    run_until(qtbot, host, 5)
    row = window.levels.rows["avoid"]
    path = RULES / "avoid.rules"
    assert row._use(path)
    assert host.controller("avoid").slot.current.source == str(path)
    assert host.runner.alive
    expected = len(load_rules(path, level="avoid").program.rules)
    assert host.controller("avoid").rule_count == expected


def test_a_broken_rule_file_is_refused_with_its_diagnostics(qtbot, window, host, tmp_path):
    bad = tmp_path / "bad.rules"
    bad.write_text("0: ir0<far; v=fast\n1: ir9<far; v=0\n")
    row = window.levels.rows["avoid"]
    program = host.controller("avoid").slot.current
    assert not row._use(bad)
    assert "ir9" in row.problem.text() and f"{bad}:2:4" in row.problem.toolTip()
    assert host.controller("avoid").slot.current is program


def test_a_fuzzy_controller_runs_and_its_text_is_checked_and_applied(qtbot, window, host):
    row = window.levels.rows["avoid"]
    assert row.kind.model().item(1).isEnabled()
    fcl = ROOT / "examples" / "fuzzy" / "avoid.fcl"
    assert host.set_rules_file("avoid", fcl) == []
    controller = host.controller("avoid")
    assert type(controller).__name__ == "FuzzyController"
    run_until(qtbot, host, 5)
    editor = window.editor
    editor.path = fcl
    editor.edit.setPlainText(fcl.read_text().replace("END_RULEBLOCK", "RULE 99 : IF ;\nEND_RULEBLOCK"))
    problems = editor.check()
    assert any(d.is_error for d in problems) and not editor.apply_button.isEnabled()
    editor.edit.setPlainText(fcl.read_text())
    assert not any(d.is_error for d in editor.check())
    assert host.apply_rules("avoid", fcl.read_text(), str(fcl)) == []


def test_a_rule_file_chosen_while_a_fuzzy_controller_runs_takes_over_at_the_reset(
        qtbot, window, host):
    # it used to be handed to the running fuzzy controller, fail to compile there as FCL,
    # and be dropped without a word
    fcl = ROOT / "examples" / "fuzzy" / "avoid.fcl"
    assert host.set_rules_file("avoid", fcl) == []
    run_until(qtbot, host, 3)
    messages = []
    host.message.connect(messages.append)
    rules = ROOT / "examples" / "rules" / "avoid.rules"
    assert host.set_rules_file("avoid", rules) == []
    assert messages == ["the new controller takes over at the next reset"]
    assert type(host.controller("avoid")).__name__ == "FuzzyController"
    host.stop()
    qtbot.waitUntil(lambda: host.state() is State.FINISHED, timeout=WAIT_MS)
    host.reset()
    controller = host.controller("avoid")
    assert type(controller).__name__ == "DecisionTreeController"
    assert controller.name == rules.name


def test_the_highlighter_colours_the_parts_of_a_rule(qtbot, window):
    from exmor.gui.highlighter import STYLES

    editor = window.editor
    editor.edit.setPlainText("3: ir0<close; #5; v=fast  // go\n")
    block = editor.edit.document().firstBlock()
    formats = {(f.start, f.length): f.format.foreground().color().name()
               for f in block.layout().formats()}
    colour = {name: fmt.foreground().color().name() for name, fmt in STYLES.items()}
    assert formats[(0, 1)] == colour["rule"]
    assert formats[(3, 3)] == colour["variable"]  # ir0
    assert formats[(6, 1)] == colour["operator"]
    assert formats[(7, 5)] == colour["name"]  # close
    assert formats[(14, 2)] == colour["jump"]  # #5
    assert formats[(18, 1)] == colour["variable"]  # v
    assert formats[(20, 4)] == colour["name"]  # fast
    assert formats[(26, 5)] == colour["comment"]


def test_a_fuzzy_controller_is_coloured_as_fcl_and_rules_again_after_it(qtbot, window):
    from exmor.gui.highlighter import STYLES

    colour = {name: fmt.foreground().color().name() for name, fmt in STYLES.items()}
    editor = window.editor

    def first_line_formats():
        block = editor.edit.document().firstBlock()
        return {(f.start, f.length): f.format.foreground().color().name()
                for f in block.layout().formats()}

    assert editor.open_file(ROOT / "examples" / "fuzzy" / "avoid.fcl")
    line = editor.edit.document().firstBlock().text()
    assert line.startswith("(*")  # the header comment
    assert first_line_formats()[(0, len(line))] == colour["comment"]
    block = editor.edit.document().firstBlock()
    while not block.text().startswith("FUNCTION_BLOCK"):
        block = block.next()
    keyword = {(f.start, f.length): f.format.foreground().color().name()
               for f in block.layout().formats()}
    assert keyword[(0, len("FUNCTION_BLOCK"))] == colour["keyword"]
    assert editor.open_file(RULES / "avoid.rules")
    editor.edit.setPlainText("FUZZIFY ir0")  # words a rule file does not know
    assert first_line_formats() == {(8, 3): colour["variable"]}


def test_the_editor_follows_the_level_chosen(qtbot, window, host):
    editor = window.editor
    assert editor.level == "avoid"
    assert host.set_level("goal")
    assert editor.level == "goal" and editor.path.name == "goal.rules"
    editor.edit.setPlainText(editor.text + "// mine\n")
    assert host.set_level("forward")
    assert editor.level == "goal" and editor.modified  # the user's changes stay


def test_the_forward_level_takes_a_fuzzy_wall_follower_and_the_editor_shows_it(qtbot, window,
                                                                             host):
    row = window.levels.rows["forward"]
    assert row.kind.model().item(1).isEnabled()
    fcl = ROOT / "examples" / "fuzzy" / "wall_follow_left.fcl"
    assert host.set_rules_file("forward", fcl) == []
    controller = host.controller("forward")
    assert type(controller).__name__ == "FuzzyController"
    assert host.rules_path("forward") == fcl
    run_until(qtbot, host, 30)
    window.frame()
    assert "wall_follow_left" in row.file.text()
    host.stop()
    host.reset()  # the choice survives a reset
    assert type(host.controller("forward")).__name__ == "FuzzyController"
    assert host.set_rules_file("forward", None) == []  # Default: straight again
    assert host.controller("forward") is None


def test_a_long_comment_wraps_at_the_docks_edge_and_keeps_its_line_number(qtbot, window):
    editor = window.editor
    editor.show_level("avoid")
    comment = "// " + " ".join(["a comment a teacher wrote for the class"] * 6)
    editor.edit.setPlainText(comment + "\n0: ir2<farr; v=0\n")
    editor.edit.resize(300, 200)
    editor.edit.show()
    qtbot.waitExposed(editor.edit)
    block = editor.edit.document().firstBlock()
    assert block.layout().lineCount() > 1  # shown whole, on several rows
    editor.check()
    assert [(d.line, d.col) for d in errors(editor)] == [(2, 8)]  # still text line 2


def test_rules_applied_during_a_run_are_kept_in_its_run_log(qtbot, window, host):
    from tests.gui.conftest import run_until

    run_until(qtbot, host, 5)
    host.pause()  # so that "now" stands still while the change is looked at
    qtbot.waitUntil(lambda: host.state() is State.PAUSED, timeout=WAIT_MS)
    text = "0: ir2<far; v=0, phi=r_fast\n"
    assert not [d for d in host.apply_rules("avoid", text, "mine.rules") if d.is_error]
    changes = host.session.runlog.settings["program_changes"]
    assert [(c["level"], c["file"], c["text"]) for c in changes] == [
        ("avoid", "mine.rules", text)]
    assert host.session.last.time - 0.2 <= changes[0]["after"] <= host.session.last.time + 0.2
