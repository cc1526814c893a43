"""Saving a run's log while it goes and after; the folder where the window keeps its logs."""

from __future__ import annotations

import json
import os
from datetime import datetime
from pathlib import Path

import pytest

from exmor.behaviours.percept import Goal
from exmor.session.experiment import Experiment, ExperimentError, build_session
from exmor.session.run_folder import default_runs_dir, new_log_path, prune


def test_a_copy_taken_mid_run_has_every_tick_so_far_and_the_final_one_the_result(tmp_path):
    session = build_session(Experiment(level="goal", goal=Goal(200, -100), seed=2,
                                       log_path=tmp_path / "live.csv"))
    try:
        session.start()
        for _ in range(30):
            session.step()
        early = session.save_log(tmp_path / "copies" / "early")  # .csv is added
        assert early == tmp_path / "copies" / "early.csv"
        rows = early.read_text().splitlines()
        assert len(rows) == 1 + 30 and rows[0].startswith("tick,time,raw0")
        meta = json.loads(early.with_suffix(".json").read_text())
        assert meta["log"] == "early.csv" and meta["result"] is None
        assert meta["settings"]["seed"] == 2
        result = session.run()
        final = session.save_log(tmp_path / "final.csv")
    finally:
        session.close()
    assert len(final.read_text().splitlines()) == 1 + result.ticks
    assert json.loads(final.with_suffix(".json").read_text())["result"]["outcome"] == \
        result.outcome.value
    assert len(early.read_text().splitlines()) == 31  # the early copy is untouched


def test_saving_over_the_live_log_or_without_a_log_is_refused(tmp_path):
    live = tmp_path / "live.csv"
    session = build_session(Experiment(level="avoid", log_path=live, max_time=1))
    try:
        session.run()
        with pytest.raises(ValueError, match="log being written"):
            session.save_log(live)
    finally:
        session.close()
    unlogged = build_session(Experiment(level="avoid", max_time=1))
    try:
        with pytest.raises(ValueError, match="keeps no log"):
            unlogged.save_log(tmp_path / "x.csv")
    finally:
        unlogged.close()


def test_a_log_path_that_is_a_folder_is_a_clear_error(tmp_path):
    (tmp_path / "run.csv").mkdir()
    with pytest.raises(ExperimentError, match=r"run\.csv: cannot write the run log"):
        build_session(Experiment(level="avoid", log_path=tmp_path / "run.csv"))


def test_new_log_names_never_reuse_an_earlier_runs_name(tmp_path):
    now = datetime(2026, 12, 14, 22, 3, 0)
    first = new_log_path(tmp_path, now)
    assert first.name == "run-20261214-220300.csv"
    first.write_text("x")
    second = new_log_path(tmp_path, now)
    assert second.name == "run-20261214-220300-2.csv"
    second.with_suffix(".json").write_text("{}")  # a sidecar alone also claims the name
    assert new_log_path(tmp_path, now).name == "run-20261214-220300-3.csv"


def test_the_folder_keeps_the_newest_runs_with_their_sidecars_and_sector_logs(tmp_path):
    for i in range(6):
        log = tmp_path / f"run-2026121{i}-000000.csv"
        log.write_text("tick\n")
        log.with_suffix(".json").write_text("{}")
        os.utime(log, (1_000_000 + i, 1_000_000 + i))
    (tmp_path / "run-20261210-000000.sectors.jsonl").write_text("")  # an exploration's
    (tmp_path / "notes.csv").write_text("mine")  # not a run: never touched
    gone = prune(tmp_path, keep=4)
    assert sorted(p.name for p in gone) == ["run-20261210-000000.csv",
                                            "run-20261210-000000.json",
                                            "run-20261210-000000.sectors.jsonl",
                                            "run-20261211-000000.csv",
                                            "run-20261211-000000.json"]
    assert len(list(tmp_path.glob("run-*.csv"))) == 4 and (tmp_path / "notes.csv").exists()
    assert prune(tmp_path / "missing") == []


def test_the_runs_folder_follows_the_platforms_conventions():
    assert default_runs_dir(environ={"XDG_STATE_HOME": "/s"}, windows=False) == \
        Path("/s/exmor/runs")
    assert default_runs_dir(environ={"XDG_STATE_HOME": "relative"}, windows=False) == \
        Path.home() / ".local" / "state" / "exmor" / "runs"
    assert default_runs_dir(environ={"LOCALAPPDATA": r"C:\Users\s\AppData\Local"},
                            windows=True).parts[-2:] == ("exmor", "runs")
