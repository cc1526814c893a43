"""Whole runs on the twin: goals reached, no collisions, odometry, and every way a run ends."""

from __future__ import annotations

import json
import math
import subprocess
import sys

import pytest

from exmor.behaviours.arbitration import Arbiter
from exmor.behaviours.percept import Goal
from exmor.session.experiment import Experiment, ExperimentError, build_session
from exmor.session.options import Options, SensorOptions
from exmor.session.records import Outcome
from exmor.session.session import SessionError, State
from tests.conftest import ROOT, WORLDS

RULES = ROOT / "examples" / "rules"
GOALS = [Goal(300, 0), Goal(250, -300), Goal(100, -400), Goal(300, -200)]


def run(**settings):
    session = build_session(Experiment(**settings))
    try:
        return session.run(), session
    finally:
        session.close()


@pytest.mark.parametrize("figure", ["fig7a_turn_then_go.rules", "fig8a_move_while_turning.rules"])
@pytest.mark.parametrize("goal", GOALS, ids=str)
def test_the_papers_goal_programs_reach_their_goals(figure, goal):
    result, _ = run(level="goal", goal=goal, goal_file=RULES / figure, seed=1)
    assert result.outcome is Outcome.GOAL_REACHED, result.message
    assert result.goal_error["distance"] <= 15
    assert result.collisions == 0


def test_figure_8a_is_faster_than_7a_for_typical_goals():
    def mean_time(figure):
        times = [run(level="goal", goal=g, goal_file=RULES / figure, ideal=True)[0].sim_time
                 for g in GOALS]
        return sum(times) / len(times)

    t7, t8 = mean_time("fig7a_turn_then_go.rules"), mean_time("fig8a_move_while_turning.rules")
    assert t8 < t7, (t7, t8)


def test_the_smooth_goal_program_also_reaches_the_goal_heading():
    result, _ = run(level="goal", goal=Goal(300, -200, -90), seed=2)
    assert result.outcome is Outcome.GOAL_REACHED
    assert abs(result.goal_error["heading"]) <= 10


@pytest.mark.parametrize("world", sorted(WORLDS.glob("*.toml")), ids=lambda p: p.stem)
def test_default_avoid_rules_keep_every_shipped_world_collision_free(world):
    result, session = run(level="forward", world=world, max_time=120, seed=0)
    assert result.outcome is Outcome.TIME_LIMIT
    assert result.collisions == 0
    assert session.link.twin.collisions == 0
    assert result.path_length > 2000  # it explored rather than dithering in a corner


def test_the_results_contacts_are_the_twins_own_count_and_time():
    # The robot pushes at the triangle's vertex (the escape off): counted per control
    # cycle, the result gave 4 contacts where the twin, on its 10 ms ticks, saw 5.
    options = Options()
    options = options.replace(goal=options.goal.replace(escape=False))
    result, session = run(level="goal", world=WORLDS / "several_obstacles.toml",
                          goal=Goal(330, -420), seed=3, options=options)
    twin = session.link.twin
    assert result.collisions == twin.contacts >= 2
    assert result.contact_time == pytest.approx(twin.collisions * 0.01)
    assert result.collisions < twin.collisions  # a push is one contact, not one per tick


def test_odometry_is_exact_on_the_noiseless_twin():
    result, _ = run(level="forward", ideal=True, max_time=20)
    assert result.collisions == 0
    # only the counters' rounding to whole pulses separates belief from truth
    assert math.hypot(result.pose.x - result.true_pose.x, result.pose.y - result.true_pose.y) < 2
    assert abs(result.pose.heading - result.true_pose.heading) < math.radians(1)


def test_odometry_drifts_with_wheel_noise():
    result, _ = run(level="forward", seed=3, max_time=60)
    drift = math.hypot(result.pose.x - result.true_pose.x, result.pose.y - result.true_pose.y)
    assert drift > 2


def last_command(session) -> bytes:
    return session.link.robot.port.device.transcript[-1].command


@pytest.mark.parametrize("ending", ["goal", "time", "stop", "ticks"])
def test_every_ending_stops_the_motors(ending):
    goal = Goal(200, 0) if ending == "goal" else None
    session = build_session(Experiment(level="goal" if goal else "forward", goal=goal,
                                       max_time=3.0 if ending == "time" else 60))
    if ending == "stop":
        session.listeners.append(lambda rec: rec.tick == 5 and session.request_stop())
    result = session.run(max_ticks=20 if ending == "ticks" else None)
    expected = {"goal": Outcome.GOAL_REACHED, "time": Outcome.TIME_LIMIT,
                "stop": Outcome.STOPPED, "ticks": Outcome.STOPPED}[ending]
    assert result.outcome is expected
    assert last_command(session) == b"D,0,0"
    assert session.link.twin.speeds() == (0, 0)
    assert session.state is State.FINISHED
    session.close()


def test_an_exception_in_a_controller_stops_the_motors():
    session = build_session(Experiment(level="forward"))

    class Broken:
        name, passive = "forward", False

        def propose(self, percept):
            if percept.time > 0.5:
                raise ZeroDivisionError("the student's level divided by zero")
            return None

    session.arbiter = Arbiter([*session.levels[:-1], Broken()])
    with pytest.raises(SessionError):
        for _ in range(100):
            session.step()
    assert session.result.outcome is Outcome.ERROR
    assert "ZeroDivisionError" in session.result.message
    assert last_command(session) == b"D,0,0"
    session.close()


def test_a_lost_link_ends_the_run_as_an_error():
    session = build_session(Experiment(level="forward", port="ksim://?disconnect=40"))
    result = session.run()
    assert result.outcome is Outcome.ERROR
    assert "link" in result.message
    session.close()


def test_pause_stops_the_motors_and_resume_goes_on():
    session = build_session(Experiment(level="forward"))
    for _ in range(5):
        session.step()
    session.pause()
    assert last_command(session) == b"D,0,0"
    assert session.state is State.PAUSED
    session.resume()
    session.step()
    assert session.link.twin.speeds() != (0, 0)
    session.close()
    assert last_command(session) == b"D,0,0"


def test_bad_settings_are_clear_errors(tmp_path):
    bad = tmp_path / "bad.rules"
    bad.write_text("0: ir0 < farr; v=fast\n")
    with pytest.raises(ExperimentError) as err:
        build_session(Experiment(level="goal", goal=Goal(100, 0), goal_file=bad))
    assert str(err.value).startswith(f"{bad}:1:10: error: unknown named value `farr`")
    with pytest.raises(ExperimentError, match="needs a goal"):
        build_session(Experiment(level="goal"))


def test_the_log_has_a_row_per_tick_and_its_settings(tmp_path):
    log = tmp_path / "run.csv"
    result, session = run(level="goal", goal=Goal(200, -100), log_path=log, seed=4)
    rows = log.read_text().splitlines()
    assert len(rows) == 1 + result.ticks
    header = rows[0].split(",")
    assert header[:3] == ["tick", "time", "raw0"] and "fired" in header and "true_x" in header
    meta = json.loads(log.with_suffix(".json").read_text())
    assert meta["settings"]["seed"] == 4 and meta["settings"]["goal"] == [200, -100, None]
    assert meta["result"]["outcome"] == "goal_reached"
    last = rows[-1].split(",")
    assert last[header.index("level")] == "goal"


def exmor(*args):
    return subprocess.run([sys.executable, "-m", "exmor", *args], capture_output=True,
                          text=True, cwd=ROOT, timeout=120)


def test_exmor_run_json_end_to_end():
    out = exmor("run", "--goal", "300,-200,90", "--seed", "1", "--json")
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    assert data["outcome"] == "goal_reached"
    for key in ("sim_time", "wall_time", "ticks", "path_length", "collisions", "pose",
                "true_pose", "goal", "goal_error", "controllers"):
        assert key in data
    assert data["goal"] == {"x": 300.0, "y": -200.0, "heading": 90.0}
    assert data["controllers"]["goal"]["rules"] > 0
    assert data["goal_error"]["distance"] <= 15


def test_exmor_run_exit_codes(tmp_path):
    bad = tmp_path / "bad.rules"
    bad.write_text("0: ir0 => far; v=fast\n")
    out = exmor("run", "--avoid", str(bad))
    assert out.returncode == 2
    assert f"{bad}:1:8: error: unknown operator" in out.stderr
    assert exmor("run", "--goal", "abc").returncode == 2
    lost = exmor("run", "--port", "ksim://?disconnect=30")
    assert lost.returncode == 1 and "link" in lost.stdout


def test_the_shipped_default_rules_are_the_examples():
    from exmor.session.experiment import default_rules

    assert default_rules("avoid.rules").read_text() == (RULES / "avoid.rules").read_text()
    assert default_rules("goal.rules").read_text() == (RULES / "goal_smooth.rules").read_text()
    assert default_rules("wall_follow_left.rules").read_text() == \
        (RULES / "wall_follow_left.rules").read_text()


def test_exmor_compare_ranks_the_papers_solutions(tmp_path):
    out_csv = tmp_path / "trials.csv"
    out = exmor("compare", str(RULES / "fig7a_turn_then_go.rules"),
                str(RULES / "fig8a_move_while_turning.rules"), "--seeds", "1", "--ideal",
                "--goals", "300,-200", "100,-400", "--jobs", "2", "--csv", str(out_csv))
    assert out.returncode == 0, out.stderr
    lines = out.stdout.splitlines()
    assert lines[0].split()[:3] == ["#", "file", "reached"]
    ranked = [line.split()[1] for line in lines[2:]]
    assert ranked == ["fig8a_move_while_turning.rules", "fig7a_turn_then_go.rules"]
    assert "2/2" in lines[2] and "2/2" in lines[3]
    assert "4/4" in out.stderr  # the progress bar reached the end
    assert len(out_csv.read_text().splitlines()) == 1 + 4


def test_exmor_compare_refuses_a_broken_file_before_running(tmp_path):
    bad = tmp_path / "student.rules"
    bad.write_text("0: alpha>pos_smal; v=0, phi=r_fast\n")
    out = exmor("compare", str(bad))
    assert out.returncode == 2
    assert (f"{bad}:1:10: error: unknown named value `pos_smal` (did you mean `pos_small`?)"
            in out.stderr)


def test_exmor_compare_ranks_avoid_controllers_by_trials_without_a_contact(tmp_path):
    timid = tmp_path / "timid.rules"
    timid.write_text("// level: avoid\n"  # stops dead at anything ahead, turns on the spot
                     "0: ir2<far; v=0, phi=l_fast\n1: ir3<far; v=0, phi=l_fast\n")
    out = exmor("compare", "--level", "avoid", str(timid), str(RULES / "avoid.rules"),
                "--world", str(WORLDS / "several_obstacles.toml"), "--seeds", "1", "--ideal",
                "--max-time", "40", "--jobs", "1")
    assert out.returncode == 0, out.stderr
    lines = out.stdout.splitlines()
    assert "no contact" in lines[0] and "mean time" not in lines[0]
    assert [line.split()[1] for line in lines[2:]] == ["avoid.rules", "timid.rules"]
    assert "1/1" in lines[2] and "0/1" in lines[3]


def test_exmor_compare_ranks_wall_followers_by_loops_closed(tmp_path):
    out_csv = tmp_path / "trials.csv"
    out = exmor("compare", "--level", "follow-wall", str(RULES / "wall_follow_right.rules"),
                str(RULES / "wall_follow_left.rules"), "--seeds", "1", "--jobs", "1",
                "--csv", str(out_csv))
    assert out.returncode == 0, out.stderr
    lines = out.stdout.splitlines()
    assert [line.split()[1] for line in lines[2:]] == ["wall_follow_left.rules",
                                                        "wall_follow_right.rules"]
    assert "1/1" in lines[2] and "0/1" in lines[3]  # the right-hand follower loses the wall
    rows = out_csv.read_text().splitlines()
    assert rows[0].split(",")[3] == "closed" and len(rows) == 3


def test_exmor_compare_avoid_refuses_a_second_avoid_file():
    out = exmor("compare", "--level", "avoid", str(RULES / "avoid.rules"),
                "--avoid", str(RULES / "avoid.rules"))
    assert out.returncode == 2 and "--avoid" in out.stderr


def test_exmor_compare_refuses_a_missing_world_before_running(tmp_path):
    out = exmor("compare", str(ROOT / "examples" / "rules" / "goal_smooth.rules"),
                "--world", str(tmp_path / "nowhere.toml"))
    assert out.returncode == 2 and "nowhere.toml" in out.stderr
    assert "[" not in out.stderr  # refused before any trial ran: no progress bar


PLUGIN = '''
from exmor.behaviours import ControlOutput, MotionCommand, Proposal

class Spin:
    name = "spin"
    passive = False

    def propose(self, percept):
        return Proposal(MotionCommand(0.0, 45.0), fired="spin")

class Careful:
    name = "careful"
    reads = frozenset({"ir2", "ir3"})

    def decide(self, inputs):
        if min(inputs["ir2"], inputs["ir3"]) < 60:
            return ControlOutput(MotionCommand(-20.0, 0.0), "back", ("back",))
        return None
'''


@pytest.fixture
def plugin(tmp_path):
    """A real distribution with entry points, on the path of the `exmor` we start."""
    (tmp_path / "student_plugin.py").write_text(PLUGIN)
    info = tmp_path / "student_plugin-1.0.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: student-plugin\nVersion: 1.0\n")
    (info / "entry_points.txt").write_text(
        "[exmor.levels]\nspin = student_plugin:Spin\n\n"
        "[exmor.controllers]\ncareful = student_plugin:Careful\n")
    return tmp_path


def test_exmor_run_uses_a_plugins_level_and_controller(plugin, tmp_path):
    import os

    log = tmp_path / "run.csv"
    env = {**os.environ, "PYTHONPATH": str(plugin)}
    out = subprocess.run([sys.executable, "-m", "exmor", "run", "--avoid", "careful",
                          "--add-level", "spin", "--max-time", "2", "--json", "--log", str(log)],
                         capture_output=True, text=True, cwd=ROOT, timeout=120, env=env)
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    assert data["controllers"]["avoid"] == {"file": "careful", "rules": None}
    rows = log.read_text().splitlines()
    header = rows[0].split(",")
    levels = {row.split(",")[header.index("level")] for row in rows[1:]}
    assert levels == {"spin"}  # nothing in front: the plugin level on top drives
    assert abs(data["true_pose"]["heading"]) > 45  # it spun


def test_an_unknown_plugin_level_is_a_clear_error():
    out = exmor("run", "--add-level", "no_such_level")
    assert out.returncode == 2
    assert "no_such_level" in out.stderr


def test_a_fixed_tick_period_paces_the_loop():
    from exmor.session.options import Options

    options = Options()
    options = options.replace(loop=options.loop.replace(period=0.25))
    result, _ = run(level="forward", max_time=5.0, options=options)
    assert result.ticks in (20, 21)  # one tick every 0.25 s of the run's clock
    free, _ = run(level="forward", max_time=5.0)
    assert free.ticks > 60  # as fast as the link allows: about 16 Hz at 9600 baud


@pytest.mark.parametrize("sig", ["SIGINT", "SIGTERM"])
def test_a_signal_ends_a_run_cleanly_and_the_log_records_it(sig, tmp_path):
    import signal
    import time

    log = tmp_path / "run.csv"
    # a wall clock, as a robot's, running ten times as fast: the rows come sooner
    proc = subprocess.Popen([sys.executable, "-m", "exmor", "run", "--port",
                             "ksim://?clock=wall&rate=10", "--max-time", "600", "--json",
                             "--log", str(log)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=ROOT)
    deadline = time.monotonic() + 30
    while time.monotonic() < deadline and (not log.exists() or log.stat().st_size < 2000):
        time.sleep(0.1)  # wait until the run is under way (rows are flushed every 50 ticks)
    proc.send_signal(getattr(signal, sig))
    out, err = proc.communicate(timeout=30)
    assert proc.returncode == 128 + getattr(signal, sig), err  # 130 for Ctrl-C, 143 for SIGTERM
    data = json.loads(out)
    assert data["outcome"] == "interrupted"
    assert ("Ctrl-C" if sig == "SIGINT" else "SIGTERM") in data["message"]
    meta = json.loads(log.with_suffix(".json").read_text())
    assert meta["result"]["outcome"] == "interrupted"


def test_exmor_run_gives_the_forward_level_a_wall_follower(tmp_path):
    log = tmp_path / "wall.csv"
    out = exmor("run", "--world", str(WORLDS / "empty.toml"), "--level", "forward",
                "--forward", str(RULES / "wall_follow_left.rules"), "--max-time", "60",
                "--json", "--log", str(log))
    assert out.returncode == 0, out.stderr
    result = json.loads(out.stdout)
    assert result["controllers"]["forward"]["file"].endswith("wall_follow_left.rules")
    rows = log.read_text().splitlines()
    header = rows[0].split(",")
    levels = [row.split(",")[header.index("level")] for row in rows[1:]]
    fired = [row.split(",")[header.index("fired")] for row in rows[1:]
             if row.split(",")[header.index("level")] == "forward"]
    assert levels.count("forward") > len(levels) / 2 and len(set(fired)) > 1
    left = [float(row.split(",")[header.index("ir0")]) for row in rows[len(rows) // 2:]]
    assert sum(d < 80 for d in left) / len(left) > 0.7  # the wall stays on its left
    assert json.loads(log.with_suffix(".json").read_text())["settings"][
        "forward_controller"].endswith("wall_follow_left.rules")


def test_a_broken_forward_controller_is_refused_before_the_robot_moves(tmp_path):
    broken = tmp_path / "f.rules"
    broken.write_text("0: ir0<clse; v=fast, phi=0\n")
    out = exmor("run", "--level", "forward", "--forward", str(broken), "--max-time", "1")
    assert out.returncode == 2
    assert f"{broken}:1:" in out.stderr and "clse" in out.stderr


def test_the_calibration_follows_the_light_of_the_twins_world(tmp_path):
    """`sensors.profile = "auto"` (the default) reads the IR with the profile shipped for
    the world's light; a profile named outright is kept, whatever the light."""
    daylight = tmp_path / "daylight.toml"
    daylight.write_text((WORLDS / "empty.toml").read_text().replace(
        'light = "darkness"', 'light = "daylight"'))
    for world, options, light in ((daylight, Options(), "daylight"),
                                  (WORLDS / "empty.toml", Options(), "darkness"),
                                  (None, Options(), "darkness"),
                                  (daylight, Options(sensors=SensorOptions(profile="darkness")),
                                   "darkness")):
        session = build_session(Experiment(world=world, options=options, max_time=1))
        try:
            assert session.profile.light == light, world
        finally:
            session.close()


def test_a_goal_beside_two_walls_in_daylight_is_reached_when_the_light_is_calibrated():
    # room 310097 (daylight): a goal 45 mm from the top wall and 60 mm from the right one.
    # Read with the darkness profile the walls seemed 15-30 mm nearer than they were, the
    # last approach saw them in the way, and the robot went round the room for 120 s.
    from exmor.khepera.twin.rooms import generate_room

    room, goal = generate_room(310097), Goal(-189, -308)
    assert room.light == "daylight"
    result, _ = run(level="goal", world=room, goal=goal, seed=310097, ideal=True,
                    max_time=120)
    assert result.outcome is Outcome.GOAL_REACHED, result.message
    darkness = Options(sensors=SensorOptions(profile="darkness"))
    miscalibrated, _ = run(level="goal", world=room, goal=goal, seed=310097, ideal=True,
                           max_time=120, options=darkness)
    assert miscalibrated.outcome is Outcome.TIME_LIMIT


def test_exmor_run_warns_when_the_calibration_was_measured_in_another_light(tmp_path):
    daylight = tmp_path / "daylight.toml"
    daylight.write_text((WORLDS / "empty.toml").read_text().replace(
        'light = "darkness"', 'light = "daylight"'))
    options = tmp_path / "options.toml"
    options.write_text('[sensors]\nprofile = "darkness"\n')
    args = [sys.executable, "-m", "exmor", "run", "--world", str(daylight), "--max-time", "1"]
    warned = subprocess.run(args + ["--options", str(options)], capture_output=True,
                            text=True, cwd=ROOT)
    assert warned.returncode == 0, warned.stderr
    assert "exmor run: warning: IR calibration of darkness, a world lit by daylight\n  the " \
           "calibration 'twin, darkness' was measured in darkness: distances will read " \
           "nearer than they are" in warned.stderr
    quiet = subprocess.run(args, capture_output=True, text=True, cwd=ROOT)  # auto
    assert quiet.returncode == 0 and "warning" not in quiet.stderr
