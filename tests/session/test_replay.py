"""Replaying a run log: records, paths and the map rebuilt at any tick."""

from __future__ import annotations

import math
import os
import re
import shutil
import subprocess
import sys
from dataclasses import replace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from exmor.behaviours.percept import Goal
from exmor.session.experiment import Experiment, build_session
from exmor.session.mapping import MapSettings
from exmor.session.replay import MapReplay, Recording, ReplayError
from exmor.session.runlog import COLUMNS
from tests.conftest import ROOT

ONE_OBSTACLE = ROOT / "examples" / "worlds" / "one_obstacle.toml"


def live_run(log, **changes):
    """Run a session on the twin; its records as they were made, its final map, its result."""
    exp = Experiment(level="forward", world=ONE_OBSTACLE, map=MapSettings(method="elfes"),
                     log_path=log, max_time=20, seed=3).with_(**changes)
    session = build_session(exp)
    records = []
    session.listeners.append(records.append)
    try:
        result = session.run()
        image = session.map_sink.grid_map.probability_image() if session.map_sink else None
    finally:
        session.close()
    return records, image, result


@pytest.fixture(scope="module")
def mapped(tmp_path_factory):
    log = tmp_path_factory.mktemp("mapped") / "run.csv"
    records, image, result = live_run(log)
    return log, records, image, result


def test_the_loaded_records_are_the_live_ones_to_the_logs_rounding(mapped):
    log, live, _, result = mapped
    rec = Recording.load(log)
    assert len(rec.records) == result.ticks == len(live) > 50
    assert rec.settings["seed"] == 3 and rec.result["ticks"] == result.ticks
    for got, want in zip(rec.records, live):
        assert (got.tick, got.raw, got.ambient, got.wheels) == \
               (want.tick, want.raw, want.ambient, want.wheels)
        assert (got.level, got.fired) == (want.level, want.fired)
        assert got.time == pytest.approx(want.time, abs=5e-5)
        for g, w in zip(got.distances, want.distances):
            assert g == w == math.inf or abs(g - w) <= 0.05 + 1e-9
        for g, w in ((got.pose, want.pose), (got.true_pose, want.true_pose)):
            assert abs(g.x - w.x) <= 0.005 + 1e-9 and abs(g.y - w.y) <= 0.005 + 1e-9
            turn = math.remainder(g.heading - w.heading, math.tau)
            assert abs(turn) <= math.radians(0.005) + 1e-12  # back in radians
        assert got.command.v == pytest.approx(want.command.v, abs=0.005)
    assert any(math.isinf(d) for r in rec.records for d in r.distances)


def test_index_at_the_edges_and_the_paths(mapped):
    rec = Recording.load(mapped[0])
    times = [r.time for r in rec.records]
    assert rec.index_at(-1.0) == 0 and rec.index_at(times[0]) == 0
    assert rec.index_at(times[5]) == 5 and rec.index_at((times[5] + times[6]) / 2) == 5
    assert rec.index_at(rec.duration) == rec.index_at(1e9) == len(times) - 1
    assert rec.duration == times[-1] > 15
    path = rec.path_until(3)
    assert path == [(r.pose.x, r.pose.y) for r in rec.records[:4]]
    assert len(rec.path_until(10 ** 6)) == len(times)
    assert rec.true_path_until(3) == [(r.true_pose.x, r.true_pose.y) for r in rec.records[:4]]
    assert rec.world_path == ONE_OBSTACLE


def test_the_replayed_map_is_the_live_map(mapped):
    log, live_records, live, _ = mapped
    last = len(live_records) - 1
    # Fed the records exactly as the run made them, the replay builds the run's map.
    exact = MapReplay(replace(Recording.load(log), records=tuple(live_records)))
    image = exact.image_at(last)
    assert (image.x0, image.y0, image.cell) == (live.x0, live.y0, live.cell)
    np.testing.assert_allclose(image.prob, live.prob, rtol=0, atol=1e-9)
    # From the CSV, poses (0.01 mm, 0.01 deg) and distances (0.1 mm) are rounded; Elfes's
    # evidence changes smoothly with them, so cells move by a few thousandths (0.0067 seen).
    replay = MapReplay(Recording.load(log))
    assert replay.enabled
    image = replay.image_at(last)
    assert (image.x0, image.y0, image.cell) == (live.x0, live.y0, live.cell)
    np.testing.assert_allclose(image.prob, live.prob, rtol=0, atol=0.02)
    # ...which is far below what one tick more or less changes (0.2 here).
    early = replay.image_at(last - 1).prob
    assert early.shape != live.prob.shape or np.abs(early - live.prob).max() > 0.1


def test_going_back_gives_the_same_map_as_going_forward(mapped, monkeypatch):
    monkeypatch.setattr(MapReplay, "CHECKPOINT_EVERY", 40)  # make the checkpoints count
    rec = Recording.load(mapped[0])
    replay = MapReplay(rec)
    indices = [0, 30, 90, len(rec.records) - 1]
    forwards = [replay.image_at(i) for i in indices]
    backwards = [replay.image_at(i) for i in reversed(indices)][::-1]
    fresh = [MapReplay(rec).image_at(i) for i in indices]
    for a, b, c in zip(forwards, backwards, fresh):
        assert np.array_equal(a.prob, b.prob) and np.array_equal(a.prob, c.prob)
        assert (a.x0, a.y0) == (b.x0, b.y0) == (c.x0, c.y0)
    assert not np.array_equal(forwards[1].prob, forwards[2].prob)


def test_a_run_that_reached_its_goal_replays_its_map(tmp_path):
    # The tick that arrives ends the run before the map level sees its percept.
    records, live, result = live_run(tmp_path / "goal.csv", level="goal", world=None,
                                     goal=Goal(200, -100), seed=2, max_time=60)
    assert result.outcome.value == "goal_reached"
    rec = replace(Recording.load(tmp_path / "goal.csv"), records=tuple(records))
    image = MapReplay(rec).image_at(len(records) - 1)
    np.testing.assert_allclose(image.prob, live.prob, rtol=0, atol=1e-9)


def test_a_log_without_its_sidecar_replays_without_a_map(mapped, tmp_path):
    log = tmp_path / "alone.csv"
    shutil.copy(mapped[0], log)
    rec = Recording.load(log)
    assert len(rec.records) == len(mapped[1])
    assert rec.settings == {} and rec.result is None and rec.world_path is None
    replay = MapReplay(rec)
    assert not replay.enabled and replay.image_at(5) is None


def test_a_run_without_mapping_has_no_map(tmp_path):
    live_run(tmp_path / "plain.csv", map=None, max_time=2)
    rec = Recording.load(tmp_path / "plain.csv")
    assert rec.records and rec.settings["map"] is None
    replay = MapReplay(rec)
    assert replay.enabled is False and replay.image_at(0) is None


def damaged(mapped, tmp_path, edit):
    lines = mapped[0].read_text().splitlines()
    log = tmp_path / "damaged.csv"
    log.write_text("\n".join(edit(lines)) + "\n")
    with pytest.raises(ReplayError) as info:
        Recording.load(log)
    return log, str(info.value)


def with_field(lines: list[str], index: int, column: str, value: str) -> list[str]:
    """`lines` with `column` of line `index` (0: the header) set to `value`."""
    fields = lines[index].split(",")
    fields[COLUMNS.index(column)] = value
    lines[index] = ",".join(fields)
    return lines


def test_a_position_beyond_any_run_is_refused_at_its_place(mapped, tmp_path):
    # every x 1e308: the replayed map failed deep in the Elfes update (IndexError)
    log, message = damaged(mapped, tmp_path, lambda lines: with_field(lines, 3, "x", "1e308"))
    assert message == (f"{log}:4:{COLUMNS.index('x') + 1}: x should be a number within ±1e+07 "
                       "(mm or degrees), got '1e308'")


def test_a_sidecar_nested_too_deep_or_naming_no_map_is_a_message(mapped, tmp_path):
    log = tmp_path / "run.csv"
    shutil.copy(mapped[0], log)
    log.with_suffix(".json").write_text("[" * 100_000 + "]" * 100_000)  # RecursionError
    with pytest.raises(ReplayError, match="its JSON is nested too deep"):
        Recording.load(log)
    sidecar = mapped[0].with_suffix(".json").read_text().replace('"cell": 5.0', '"cell": 0')
    assert '"cell": 0' in sidecar
    log.with_suffix(".json").write_text(sidecar)
    recording = Recording.load(log)
    with pytest.raises(ReplayError, match="make no map: the cell size must be"):
        MapReplay(recording)  # (the window made it: `exmor replay` ended in a traceback)
    out = subprocess.run([sys.executable, "-m", "exmor", "replay", str(log), "--screenshot",
                          str(tmp_path / "x.png")], capture_output=True, text=True, cwd=ROOT,
                         timeout=120, env={**os.environ, "QT_QPA_PLATFORM": "offscreen"})
    assert out.returncode == 2 and "Traceback" not in out.stderr
    assert out.stderr.startswith("exmor replay: ") and "make no map" in out.stderr


def test_a_bad_number_is_reported_by_line_and_column(mapped, tmp_path):
    log, message = damaged(mapped, tmp_path, lambda lines: with_field(lines, 4, "ir3", "near"))
    assert message.startswith(f"{log}:5:{COLUMNS.index('ir3') + 1}: ir3 ")
    assert "'near'" in message


def test_a_header_without_a_column_names_it(mapped, tmp_path):
    def drop_heading(lines):
        lines[0] = lines[0].replace(",heading,", ",course,")
        return lines

    log, message = damaged(mapped, tmp_path, drop_heading)
    assert message == f"{log}: the header lacks the column heading"


def test_a_short_row_names_the_first_missing_field(mapped, tmp_path):
    log, message = damaged(mapped, tmp_path,
                           lambda lines: lines[:2] + [lines[2].rsplit(",", 3)[0]])
    assert message.startswith(f"{log}:3:{len(COLUMNS) - 2}: expected {len(COLUMNS)} fields")


def test_empty_missing_and_headerless_files_are_file_errors(mapped, tmp_path):
    empty = tmp_path / "empty.csv"
    empty.write_text("")
    with pytest.raises(ReplayError, match="^" + re.escape(f"{empty}: the file is empty")):
        Recording.load(empty)
    with pytest.raises(ReplayError, match=r"nothing\.csv: no such run log"):
        Recording.load(tmp_path / "nothing.csv")
    log, message = damaged(mapped, tmp_path, lambda lines: lines[1:])
    assert message.startswith(f"{log}: no header")


@pytest.fixture(scope="module")
def explored(tmp_path_factory):
    """An ideal exploration of Figure 5's arena, its log and its pictures as they were made."""
    log = tmp_path_factory.mktemp("explored") / "run.csv"
    session = build_session(Experiment(level="explore", world=ONE_OBSTACLE, ideal=True,
                                       log_path=log, max_time=None))
    live = []  # (time, picture) whenever the picture changed
    session.listeners.append(lambda record: live.append(
        (record.time, session.explore_level.picture())))
    try:
        result = session.run()
    finally:
        session.close()
    return log, live, result


def test_an_exploration_replays_its_sectors_as_they_were(explored):
    log, live, result = explored
    rec = Recording.load(log)
    assert result.outcome.value == "explored" and 5 < len(rec.explorations) < len(rec.records)
    for index in (0, len(rec.records) // 3, len(rec.records) // 2, len(rec.records) - 1):
        assert rec.exploration_at(index) == live[index][1], index
    first_grid = next(i for i, (_, p) in enumerate(live) if p.sectors is not None)
    assert rec.exploration_at(first_grid - 1).sectors is None  # before the outer wall closed
    assert rec.exploration_at(first_grid).sectors is not None
    last = rec.exploration_at(len(rec.records) - 1)
    assert last.phase.value == "done" and last.sectors.states == live[-1][1].sectors.states


def test_a_run_that_did_not_explore_has_no_sectors(mapped):
    log = mapped[0]
    assert Recording.load(log).explorations == ()
    assert Recording.load(log).exploration_at(10) is None


@pytest.mark.parametrize("damage, where, says", [
    ('{"t": 1.0, "picture": ', ":2:", "not valid JSON"),
    ('{"picture": {}}', ":2:1:", "a time `t`"),
    ('{"t": 0.5, "picture": {"phase": "done", "sectors": null, "target": null}}', ":2:1:",
     "goes back"),
    ('{"t": 9999, "picture": {"phase": "dancing", "sectors": null, "target": null}}', ":2:1:",
     "unknown phase 'dancing'"),
    ('{"t": 9999, "picture": {"phase": "done", "target": null, "sectors": {"x0": 0, "y0": 0, '
     '"size": 80, "rows": ["ufq"], "temporary": []}}}', ":2:1:", "unknown sector letter 'q'"),
])
def test_a_damaged_sector_log_is_reported_by_line(explored, tmp_path, damage, where, says):
    log = explored[0]
    copy_log = tmp_path / "run.csv"
    shutil.copy(log, copy_log)
    lines = (log.parent / "run.sectors.jsonl").read_text().splitlines()
    (tmp_path / "run.sectors.jsonl").write_text("\n".join([lines[1], damage, *lines[2:]]) + "\n")
    with pytest.raises(ReplayError) as caught:
        Recording.load(copy_log)
    message = str(caught.value)
    assert message.startswith(str(tmp_path / "run.sectors.jsonl") + where), message
    assert says in message


def test_a_saved_copy_of_an_exploration_log_keeps_its_sectors(tmp_path):
    session = build_session(Experiment(level="explore", world=ONE_OBSTACLE, ideal=True,
                                       log_path=tmp_path / "live.csv", max_time=40))
    try:
        session.run()
        copy_path = session.save_log(tmp_path / "copy.csv")
    finally:
        session.close()
    original, copied = Recording.load(tmp_path / "live.csv"), Recording.load(copy_path)
    assert copied.explorations == original.explorations and len(copied.explorations) > 1


_SECTOR_LINES = st.sampled_from([
    '{"t": 0.1, "picture": {"phase": "seek the outer wall", "sectors": null, "target": null}}',
    '{"t": 5, "picture": {"phase": "done", "target": [1, 2], "sectors": {"x0": 0, "y0": -80,'
    ' "size": 80, "rows": ["uf", "ox"], "temporary": [[0, 1]]}}}',
    '{"t": 7, "picture": {"phase": "done", "sectors": {"x0": 0, "y0": 0, "size": 0, "rows":'
    ' ["u"], "temporary": []}, "target": null}}',
    '{"t": 8, "picture": {"phase": "done", "sectors": {"rows": ["uu", "u"]}, "target": 3}}',
    '{"t": 9, "picture": {"phase": 4}}', '{"t": "soon"}', '{"t": NaN, "picture": null}',
    '{"t": 1e400}', "[]", "null", "{", '{"t": 2, "picture": {"phase": "done", "sectors":'
    ' {"x0": 0, "y0": 0, "size": 80, "rows": ["uz"], "temporary": [[0]]}, "target": null}}',
    "", "   ", '{"t": true, "picture": {}}', "\x00", "ünïcode",
])


@settings(max_examples=300, deadline=None)
@given(st.lists(_SECTOR_LINES, max_size=8))
def test_any_sector_log_gives_pictures_or_a_positioned_replay_error(mapped, tmp_path_factory,
                                                                    lines):
    folder = tmp_path_factory.mktemp("sectors")
    shutil.copy(mapped[0], folder / "run.csv")
    (folder / "run.sectors.jsonl").write_text("\n".join(lines) + "\n", encoding="utf-8")
    try:
        recording = Recording.load(folder / "run.csv")
    except ReplayError as exc:
        assert re.match(re.escape(str(folder / "run.sectors.jsonl")) + r":\d+:\d+: ", str(exc))
    else:
        times = [t for t, _ in recording.explorations]
        assert times == sorted(times) and all(math.isfinite(t) for t in times)
        middle = recording.exploration_at(len(recording.records) // 2)
        assert middle is None or middle.phase.value in ("seek the outer wall", "done")
