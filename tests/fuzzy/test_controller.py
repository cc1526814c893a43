"""FuzzyController as a level's Controller, and FuzzySlot's contract: checked first,
swapped between ticks, a broken file never replaces the running controller."""

from __future__ import annotations

import math
import pickle
import threading

import pytest

from exmor.behaviours.controllers import ControlOutput, Controller, FuzzyController
from exmor.behaviours.levels import AvoidLevel
from exmor.fuzzy import FuzzySlot, compile_fcl, load_fcl
from exmor.language import DEFAULT_NAMES, RulesError
from exmor.language_registry import FUZZY, RULES, known_language, language_of

from .golden import EXAMPLES

NOTHING_SEEN = {f"ir{i}": math.inf for i in range(8)} | {"v": 0.0, "phi": 0.0}

TURN = """FUNCTION_BLOCK turn
VAR_INPUT ir2 : REAL; END_VAR
VAR_OUTPUT v : REAL; phi : REAL; END_VAR
FUZZIFY ir2 RANGE := (0 .. 100); TERM near := (0, 1) (close, 1) (far, 0); END_FUZZIFY
DEFUZZIFY v TERM stop := 0; END_DEFUZZIFY
DEFUZZIFY phi TERM right := {turn}; DEFAULT := NC; END_DEFUZZIFY
RULEBLOCK r RULE 4 : IF ir2 IS near THEN v IS stop, phi IS right; END_RULEBLOCK
END_FUNCTION_BLOCK
"""


def seen(**distances: float) -> dict[str, float]:
    return NOTHING_SEEN | distances


def turn_slot(turn: str = "90", **kwargs) -> FuzzySlot:
    slot = FuzzySlot(level="avoid", **kwargs)
    assert slot.replace(TURN.format(turn=turn), "turn.fcl") == []
    return slot


def test_it_is_a_controller_that_an_avoid_level_runs():
    controller = FuzzyController.from_file(EXAMPLES / "avoid.fcl", level="avoid")
    assert isinstance(controller, Controller)
    assert controller.name == "avoid.fcl" and controller.rule_count == 4
    assert controller.reads == {"ir0", "ir1", "ir2", "ir3", "ir4", "ir5"}
    level = AvoidLevel(controller)
    assert level.controller is controller


def test_silent_when_no_rule_fires_with_the_trace_kept():
    controller = FuzzyController(turn_slot())
    assert controller.decide(NOTHING_SEEN) is None
    trace = controller.last_trace
    assert trace.silent and trace.strengths == (0.0,) and set(trace.defaulted) == {"v", "phi"}


def test_a_firing_rule_commands_with_its_label_and_the_rules_that_fired():
    controller = FuzzyController(turn_slot())
    output = controller.decide(seen(ir2=40.0))
    assert isinstance(output, ControlOutput)
    assert (output.command.v, output.command.phi) == (0.0, 90.0)
    assert output.fired == "R4" and output.visited == ("R4",)
    assert controller.last_trace.by_rule() == {"R4": 1.0}


def test_nc_keeps_the_last_commanded_value_and_silent_ticks_change_nothing():
    text = TURN.format(turn="90").replace(
        "RULE 4 : IF ir2 IS near THEN v IS stop, phi IS right;",
        "RULE 4 : IF ir2 IS near THEN v IS stop, phi IS right; "
        "RULE 5 : IF ir2 IS NOT near THEN v IS stop;")
    slot = FuzzySlot(level="avoid")
    assert slot.replace(text, "nc.fcl") == []
    controller = FuzzyController(slot)
    assert controller.decide(seen(ir2=30.0)).command.phi == 90.0
    kept = controller.decide(seen(ir2=90.0))  # only R5 fires: phi keeps its value
    assert kept.command.phi == 90.0 and controller.last_trace.defaulted == ("phi",)


def test_from_file_keeps_warnings_and_raises_for_errors(tmp_path):
    good = tmp_path / "warn.fcl"
    good.write_text(TURN.format(turn="90").replace("VAR_INPUT ir2 : REAL;",
                                                   "VAR_INPUT ir2 : REAL; ir5 : REAL;")
                    .replace("DEFUZZIFY v", "FUZZIFY ir5 TERM near := (0, 1) (30, 0); "
                                            "END_FUZZIFY DEFUZZIFY v"), "utf-8")
    controller = FuzzyController.from_file(good, level="avoid")
    assert [d.code for d in controller.diagnostics] == ["unused"]
    bad = tmp_path / "bad.fcl"
    bad.write_text(TURN.format(turn="fats"), "utf-8")
    with pytest.raises(RulesError) as caught:
        FuzzyController.from_file(bad, level="avoid")
    assert [d.code for d in caught.value.diagnostics] == ["unknown-name"]
    assert str(bad) in caught.value.diagnostics[0].render()


def test_a_missing_file_raises_rules_error(tmp_path):
    with pytest.raises(RulesError) as caught:
        language_of(tmp_path / "gone.fcl").load_controller(tmp_path / "gone.fcl",
                                                           level="avoid", names=DEFAULT_NAMES)
    (diagnostic,) = caught.value.diagnostics
    assert diagnostic.code == "unreadable" and "cannot read the file" in diagnostic.message


def test_the_registry_knows_a_fuzzy_controller_by_its_suffix_in_any_case(tmp_path):
    assert language_of("a/b/AVOID.FCL") is FUZZY and language_of("avoid.rules") is RULES
    assert known_language("notes.txt") is None and language_of("notes.txt") is RULES
    assert load_fcl(EXAMPLES / "avoid.fcl", level="avoid", names=DEFAULT_NAMES).diagnostics == ()
    problems = load_fcl(EXAMPLES / "goal_approach.fcl", level="avoid",
                        names=DEFAULT_NAMES).diagnostics
    assert [d.code for d in problems] == ["goal-variable", "goal-variable"]
    path = EXAMPLES / "goal_approach.fcl"
    controller = language_of(path).load_controller(path, level="goal", names=DEFAULT_NAMES)
    assert isinstance(controller, FuzzyController) and controller.rule_count == 9
    assert FUZZY.runs(controller) and not RULES.runs(controller)


def test_a_controller_survives_pickling_as_its_text_and_named_values():
    program = compile_fcl(TURN.format(turn="r_fast"), "turn.fcl").program
    copy = pickle.loads(pickle.dumps(program))
    assert copy == program and copy is not program
    assert copy.evaluate(seen(ir2=30.0)) == program.evaluate(seen(ir2=30.0))


# -- the slot ------------------------------------------------------------------------------

def test_a_replaced_controller_drives_the_next_tick():
    slot = turn_slot("90")
    controller = FuzzyController(slot)
    assert controller.decide(seen(ir2=30.0)).command.phi == 90.0
    generation = slot.generation
    assert slot.replace(TURN.format(turn="-90"), "turn.fcl") == []
    assert slot.generation == generation + 1
    assert controller.decide(seen(ir2=30.0)).command.phi == -90.0


def test_a_broken_text_never_replaces_the_running_controller():
    slot = turn_slot("90")
    running = slot.current
    problems = slot.replace(TURN.format(turn="90").replace("THEN", "THAN"), "turn.fcl")
    assert [d.render() for d in problems] == [
        "turn.fcl:7:37: error: expected AND, OR or THEN, found `THAN`"]
    assert slot.current is running
    assert FuzzyController(slot).decide(seen(ir2=30.0)).command.phi == 90.0


def test_a_cleared_slot_is_silent():
    slot = turn_slot()
    slot.clear()
    controller = FuzzyController(slot)
    assert controller.decide(seen(ir2=30.0)) is None and controller.reads == frozenset()
    assert controller.rule_count == 0 and controller.last_trace is None


def test_changed_named_values_move_the_terms_at_the_next_tick():
    slot = turn_slot()
    controller = FuzzyController(slot)
    controller.decide(seen(ir2=55.0))
    assert controller.last_trace.strengths == (0.5,)  # near falls from close=50 to far=60
    assert slot.set_names(DEFAULT_NAMES.with_value("ir", "far", 70)) == []
    controller.decide(seen(ir2=55.0))
    assert controller.last_trace.strengths == (0.75,)


def test_named_values_that_drop_a_used_name_are_refused():
    slot = turn_slot()
    running = slot.current
    problems = slot.set_names(DEFAULT_NAMES.without("ir", "far"))
    assert [d.render() for d in problems] == [
        "turn.fcl:4:66: error: `far` is no longer a named sensor distance (the named values "
        "changed; define it again or change the file)"]
    assert slot.current is running and slot.names == DEFAULT_NAMES


def test_named_values_that_put_points_out_of_order_are_refused():
    slot = turn_slot()
    problems = slot.set_names(DEFAULT_NAMES.with_value("ir", "far", 40))
    assert [d.code for d in problems] == ["bad-points"]
    assert slot.names == DEFAULT_NAMES


def test_a_level_that_gives_fewer_variables_refuses():
    result = compile_fcl(TURN.format(turn="90"), "turn.fcl", available={"ir0", "ir1"})
    assert [d.render() for d in result.diagnostics] == [
        "turn.fcl:2:11: error: this level does not offer `ir2`"]
    program = compile_fcl(TURN.format(turn="90"), "turn.fcl").program
    slot = FuzzySlot(available={"ir0"})
    (problem,) = slot.install(program)
    assert problem.code == "not-available" and slot.current is None
    assert problem.message == "the controller reads `ir2`, which this level does not give"


def test_installing_rebinds_to_the_slots_named_values():
    program = compile_fcl(TURN.format(turn="r_fast"), "turn.fcl").program
    slot = FuzzySlot(names=DEFAULT_NAMES.with_value("phi", "r_fast", 120), level="avoid")
    assert slot.install(program) == []
    assert slot.current.evaluate(seen(ir2=30.0)).phi == 120.0


def test_swaps_and_name_changes_from_other_threads_are_never_lost_or_half_seen():
    slot = turn_slot("r_fast")
    controller = FuzzyController(slot)
    texts = [TURN.format(turn=turn) for turn in ("r_fast", "r_slow")]
    names = [DEFAULT_NAMES.with_value("phi", "r_fast", value) for value in (80, 100)]
    errors: list[BaseException] = []
    done = threading.Event()

    def edit(k: int) -> None:
        try:
            for i in range(200):
                assert slot.replace(texts[(i + k) % 2], "turn.fcl") == []
                assert slot.set_names(names[(i + k) % 2]) == []
        except BaseException as exc:  # noqa: BLE001 - reported below
            errors.append(exc)

    def tick() -> None:
        try:
            while not done.is_set():
                phi = controller.decide(seen(ir2=30.0)).command.phi
                assert phi in (80.0, 100.0, 30.0, 90.0)
        except BaseException as exc:  # noqa: BLE001
            errors.append(exc)

    editors = [threading.Thread(target=edit, args=(k,)) for k in range(2)]
    ticker = threading.Thread(target=tick)
    ticker.start()
    for thread in editors:
        thread.start()
    for thread in editors:
        thread.join()
    done.set()
    ticker.join()
    assert errors == []
    assert slot.generation == 1 + 2 * 2 * 200
    # the last writer's name change is in force, and the controller is bound to it
    assert slot.current.names == slot.names
