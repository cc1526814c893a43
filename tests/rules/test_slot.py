"""Runtime replacement: a running level's program swaps between two ticks, never for a text
with errors, and picks up edited named values at the next tick."""

from __future__ import annotations

import threading

import pytest

from exmor.language import DEFAULT_NAMES, RulesError
from exmor.rules import SILENCE, ProgramSlot, compile_rules

GOOD = "0: ir0<close; v=0, phi=r_fast; v=fast"
BETTER = "0: ir0<near; v=0, phi=l_fast; v=slow"


def test_an_empty_slot_is_silent():
    slot = ProgramSlot(level="avoid")
    assert slot.current is None and slot.evaluate({}) == SILENCE


def test_good_text_replaces_the_program():
    slot = ProgramSlot(level="avoid")
    assert slot.replace(GOOD, "a.rules") == []
    assert slot.evaluate({"ir0": 10})[:2] == (0.0, 90.0)
    assert slot.replace(BETTER, "b.rules") == []
    assert slot.current.source == "b.rules"
    assert slot.evaluate({"ir0": 10})[:2] == (0.0, -90.0)
    assert slot.generation == 2


def test_text_with_errors_keeps_the_running_program_and_says_why():
    slot = ProgramSlot(level="avoid")
    slot.replace(GOOD, "a.rules")
    running = slot.current
    problems = slot.replace("0: ir0=>close; v=0", "bad.rules")
    assert [str(d) for d in problems] == [
        "bad.rules:1:7: error: unknown operator `=>` (did you mean `>=`?)"]
    assert slot.current is running and slot.generation == 1


def test_text_for_another_level_is_refused_before_it_runs():
    slot = ProgramSlot(level="avoid")
    slot.replace(GOOD)
    problems = slot.replace("0: rho<near; v=0", "goal.rules")
    assert [d.code for d in problems] == ["goal-variable"]
    assert slot.current.reads == {"ir0"}


def test_warnings_do_not_stop_a_replacement():
    slot = ProgramSlot()
    problems = slot.replace("0: ir0<far; v=0; v=1\n5: ir0<far; v=2")
    assert [d.code for d in problems] == ["unreachable"] and slot.current is not None


def test_edited_named_values_apply_at_the_next_tick_without_new_text():
    slot = ProgramSlot(level="avoid")
    slot.replace(GOOD)
    assert slot.evaluate({"ir0": 45}).v == 0  # 45 < close (50)
    assert slot.set_names(DEFAULT_NAMES.with_value("ir", "close", 40)) == []
    assert slot.evaluate({"ir0": 45}).v == 100
    assert slot.names.value("ir", "close") == 40
    slot.replace(BETTER)  # later texts are compiled with the new names
    assert slot.current.names == slot.names


def test_names_that_drop_a_used_name_are_refused():
    slot = ProgramSlot()
    slot.replace(GOOD, "a.rules")
    running = slot.current
    problems = slot.set_names(DEFAULT_NAMES.without("v", "fast"))
    assert [str(d) for d in problems] == [
        "a.rules:1:34: error: `fast` is no longer a named speed "
        "(the named values changed; define it again or change the rule)"]
    assert slot.current is running and slot.names == DEFAULT_NAMES


def test_a_compiled_program_is_installed_only_if_the_level_gives_its_inputs():
    goal_program = compile_rules("0: rho<near; v=0", "g.rules").program
    slot = ProgramSlot(level="map")
    (problem,) = slot.install(goal_program)
    assert problem.render() == (
        "g.rules: error: the program reads `rho`, which level `map` does not give")
    assert slot.current is None
    with pytest.raises(RulesError):
        ProgramSlot(goal_program, level="avoid")
    assert ProgramSlot(goal_program, level="goal").current == goal_program


def test_replacing_while_another_thread_ticks_never_gives_a_mixed_result():
    slot = ProgramSlot(level="avoid")
    texts = ["0: ir0<close; v=1, phi=1; v=1, phi=1", "0: ir0<close; v=2, phi=2; v=2, phi=2"]
    slot.replace(texts[0])
    stop = threading.Event()
    seen: set[tuple[float, float]] = set()

    def control_loop() -> None:
        while not stop.is_set():
            d = slot.evaluate({"ir0": 10})
            seen.add((d.v, d.phi))

    ticker = threading.Thread(target=control_loop)
    ticker.start()
    try:
        for i in range(300):
            assert slot.replace(texts[i % 2]) == []
            assert slot.replace("0: broken") != []
    finally:
        stop.set()
        ticker.join()
    assert seen <= {(1.0, 1.0), (2.0, 2.0)}


def test_concurrent_writers_do_not_lose_a_names_change():
    slot = ProgramSlot()
    slot.replace(GOOD)
    names = DEFAULT_NAMES.with_value("v", "fast", 77)

    def writer() -> None:
        for _ in range(50):
            slot.replace(GOOD)

    threads = [threading.Thread(target=writer) for _ in range(3)]
    for t in threads:
        t.start()
    slot.set_names(names)
    for t in threads:
        t.join()
    assert slot.current.names == names and slot.evaluate({"ir0": 99}).v == 77
