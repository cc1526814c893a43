"""The `exmor` command line as a user types it."""

import argparse
import json
import random
import subprocess
import sys
from pathlib import Path

import pytest

from exmor.cli import build_parser, main
from exmor.coordinate_options import ExmorArgumentParser
from exmor.gui.arguments import add_arguments, to_argv
from tests.conftest import ROOT


def run(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "exmor", *args], capture_output=True,
                          text=True, cwd=ROOT, timeout=60)


def test_ports_lists_the_twin_and_exits_zero():
    out = run("ports")
    assert out.returncode == 0
    assert "ksim://" in out.stdout


def test_version():
    out = run("--version")
    assert out.returncode == 0 and out.stdout.startswith("exmor ")


def test_twin_with_a_bad_world_says_why(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("width = 600\nheight = -1\n")
    out = run("twin", "--pty", "--world", str(bad))
    assert out.returncode == 2
    assert str(bad) in out.stderr and "height" in out.stderr


# -- options that take coordinates: "-200,200" is a value wherever it stands ----------------


def random_number(rng: random.Random) -> str:
    """A number as a student may type it: -200, 35, -12.5, -.5, +7, 1e2, -0."""
    kind = rng.randrange(6)
    if kind == 0:
        return str(rng.randint(-3000, 3000))
    if kind == 1:
        return f"{rng.uniform(-3000, 3000):.{rng.randint(1, 3)}f}"
    if kind == 2:
        return f"-.{rng.randint(1, 99)}"
    if kind == 3:
        return f"+{rng.randint(0, 500)}"
    if kind == 4:
        return f"-{rng.randint(1, 9)}e{rng.randint(0, 2)}"
    return "-0"


def random_coordinates(rng: random.Random, *, negative_first: bool) -> str:
    numbers = [random_number(rng) for _ in range(rng.choice((2, 3)))]
    if negative_first and not numbers[0].startswith("-"):
        numbers[0] = "-" + numbers[0].lstrip("+")
    return ",".join(numbers)


def shuffled_with(rng: random.Random, option: list[str], others: list[list[str]]) -> list[str]:
    """`option` among a random choice of `others`, in a random position."""
    chosen = rng.sample(others, rng.randint(0, len(others)))
    chosen.insert(rng.randint(0, len(chosen)), option)
    return [word for group in chosen for word in group]


def option_words(flag: str, value: str, rng: random.Random) -> list[str]:
    return [f"{flag}={value}"] if rng.random() < 0.5 else [flag, value]


RUN_OTHERS = [["--seed", "3"], ["--ideal"], ["--max-time", "2.5"], ["--level", "goal"],
              ["--json"], ["--world", "examples/worlds/empty.toml"], ["--map-sensors", "0,1"]]
GUI_OTHERS = [["--world", "examples/worlds/empty.toml"], ["--level", "goal"], ["--start"],
              ["--run-for", "3"], ["--screenshot", "x.png"], ["--baud", "9600"]]


def test_a_goal_with_a_negative_first_coordinate_is_read_by_exmor_run():
    rng = random.Random(14)
    for _ in range(300):
        goal = random_coordinates(rng, negative_first=rng.random() < 0.8)
        words = shuffled_with(rng, option_words("--goal", goal, rng), RUN_OTHERS)
        args = build_parser().parse_args(["run", *words])
        assert args.goal == goal, words
        assert args.ideal == ("--ideal" in words) and args.json == ("--json" in words)
        if "--seed" in words:
            assert args.seed == 3


@pytest.mark.parametrize("goal", ["", " "])
def test_an_empty_goal_is_refused_not_taken_for_no_goal(goal):
    # `--goal "$GOAL"` with GOAL never set ran the forward level, exit 0
    out = run("run", "--goal", goal, "--max-time", "0.2")
    assert out.returncode == 2 and out.stdout == ""
    assert out.stderr.startswith("exmor run: --goal: a goal is \"X,Y\" or \"X,Y,HEADING\"")


def test_a_negative_goal_survives_exmor_gui_handing_its_options_to_the_window():
    # `exmor gui` parses its options, then hands them to the window's own parser
    # (exmor.gui.app.main); --goal=-300,350 was lost on that second parse.
    window_parser = ExmorArgumentParser(prog="exmor gui")
    add_arguments(window_parser)
    rng = random.Random(15)
    for _ in range(300):
        goal = random_coordinates(rng, negative_first=rng.random() < 0.8)
        words = shuffled_with(rng, option_words("--goal", goal, rng), GUI_OTHERS)
        first = build_parser().parse_args(["gui", *words])
        again = window_parser.parse_args(to_argv(first))
        assert again.goal == goal, words
        assert again.start == ("--start" in words)
        assert again.level == first.level and again.run_for == first.run_for


def test_to_argv_keeps_any_value_that_starts_with_a_dash():
    args = argparse.Namespace(world=Path("-odd.toml"), goal="-300,350", run_for=2.0,
                              screenshot=None, start=True)
    window_parser = argparse.ArgumentParser()  # even argparse's own rules keep them
    add_arguments(window_parser)
    again = window_parser.parse_args(to_argv(args))
    assert (again.world, again.goal, again.run_for, again.start) == \
        (Path("-odd.toml"), "-300,350", 2.0, True)


def test_compare_reads_several_goals_with_negative_coordinates_anywhere():
    rng = random.Random(16)
    others = [["--seeds", "2"], ["--ideal"], ["--max-time", "9"], ["--jobs", "1"]]
    for _ in range(300):
        goals = [random_coordinates(rng, negative_first=rng.random() < 0.7)
                 for _ in range(rng.randint(1, 4))]
        files = ["a.rules", "b.rules"][:rng.randint(1, 2)]
        files_after = rng.random() < 0.5  # `--goals G… -- FILE…`, else `FILE… --goals G…`
        words = shuffled_with(rng, ["--goals", *goals], others)
        argv = ["compare", *words, "--", *files] if files_after else ["compare", *files, *words]
        args = build_parser().parse_args(argv)
        assert args.goals == goals and [str(f) for f in args.files] == files, argv
    args = build_parser().parse_args(["compare", "a.rules", "--goals=-150,200"])
    assert args.goals == ["-150,200"]


def test_a_goal_typed_in_metres_runs_but_run_and_compare_warn_it_is_reached_at_once():
    out = run("run", "--goal", "0.4,-0.3", "--max-time", "5")
    assert out.returncode == 0 and out.stdout.startswith("goal_reached")
    assert "warning: the goal 0.4,-0.3 is 0.5 mm from the start" in out.stderr
    assert "meant in metres, that goal is 400,-300" in out.stderr
    out = run("compare", "examples/rules/fig7a_turn_then_go.rules", "--goals", "0.4,0.3",
              "400,300", "--max-time", "9")
    assert out.returncode == 0
    assert out.stderr.count("--goals: warning: the goal") == 1  # 0.4,0.3 only
    quiet = run("run", "--goal", "0,0,90", "--max-time", "5")  # a turn on the spot
    assert quiet.returncode == 0 and "warning" not in quiet.stderr


@pytest.mark.parametrize("argv, meant", [
    (["run", "--level", "Goal"], "did you mean 'goal'?"),
    (["run", "--robot", "epuk"], "did you mean 'epuck'?"),
    (["compare", "--level", "follow_wall", "a.rules"], "did you mean 'follow-wall'?"),
    (["rn"], "did you mean 'run'?"),
    (["run", "--gaol", "300,0"], "did you mean --goal?"),
    (["run", "--max_time", "3"], "did you mean --max-time?"),
])
def test_a_mistyped_choice_or_option_says_what_it_most_likely_meant(argv, meant, capsys):
    with pytest.raises(SystemExit) as caught:
        build_parser().parse_args(argv)
    assert caught.value.code == 2
    assert capsys.readouterr().err.rstrip().endswith(meant)


def test_an_option_like_none_gets_no_guess(capsys):
    with pytest.raises(SystemExit):
        build_parser().parse_args(["run", "--xyz"])
    assert capsys.readouterr().err.rstrip().endswith("unrecognized arguments: --xyz")
    with pytest.raises(SystemExit):  # run's --seed is no option of check
        build_parser().parse_args(["check", "--seed", "3", "a.rules"])
    assert capsys.readouterr().err.rstrip().endswith("unrecognized arguments: --seed")


def test_a_file_name_after_goals_is_refused_by_name_not_taken_for_a_goal():
    out = run("compare", "--goals", "-150,200", "examples/rules/fig7a_turn_then_go.rules")
    assert out.returncode == 2
    assert "'examples/rules/fig7a_turn_then_go.rules' is not numbers" in out.stderr
    assert "after --" in out.stderr


def test_other_number_options_still_refuse_words_that_are_options():
    out = run("run", "--goal", "--json")
    assert out.returncode == 2 and "--goal: expected one argument" in out.stderr


def test_exmor_run_drives_to_a_goal_behind_and_to_the_left():
    out = run("run", "--goal", "-200,200", "--max-time", "1", "--json")
    assert out.returncode == 0, out.stderr
    assert json.loads(out.stdout)["goal"] == {"x": -200.0, "y": 200.0, "heading": None}


# -- exit statuses ------------------------------------------------------------------------

def test_ctrl_c_stops_the_robot_finishes_the_log_and_exits_130(tmp_path):
    """A real robot's stand-in: the twin on a pseudo-terminal, driven by `exmor run --port`
    in another process, which gets SIGINT as from Ctrl-C in its terminal."""
    import os
    import signal
    import termios
    import time

    from tests.conftest import twin_on_pty
    from tests.khepera.test_pty import exchange

    log = tmp_path / "run.csv"
    with twin_on_pty() as (_, device):
        proc = subprocess.Popen(
            [sys.executable, "-m", "exmor", "run", "--port", device, "--level", "forward",
             "--max-time", "120", "--json", "--log", str(log)],
            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=ROOT)
        deadline = time.monotonic() + 30
        while time.monotonic() < deadline and (not log.exists() or log.stat().st_size < 2000):
            time.sleep(0.1)  # under way: the log's rows are flushed every 50 ticks
        proc.send_signal(signal.SIGINT)
        out, err = proc.communicate(timeout=30)
        assert proc.returncode == 130, (out, err)
        assert "Traceback" not in err
        fd = os.open(device, os.O_RDWR | os.O_NOCTTY)
        try:
            termios.tcflush(fd, termios.TCIOFLUSH)  # nothing the run left unread
            assert exchange(fd, b"E\n") == b"e,0,0\r\n", err  # the wheels stand still
        finally:
            os.close(fd)
    result = json.loads(out)
    assert result["outcome"] == "interrupted" and result["message"] == "Ctrl-C (SIGINT) stopped the run"
    meta = json.loads(log.with_suffix(".json").read_text())
    assert meta["result"]["outcome"] == "interrupted"
    rows = log.read_text().splitlines()[1:]
    assert len(rows) == result["ticks"] >= 50, out  # every tick is in the log


def test_a_missing_serial_device_is_said_once_and_points_to_exmor_ports():
    out = run("run", "--port", "/dev/ttyNoSuchPort0", "--max-time", "1")
    assert out.returncode == 2
    line, = out.stderr.strip().splitlines()
    assert line.startswith("exmor run: cannot open /dev/ttyNoSuchPort0: no such device")
    assert line.count("/dev/ttyNoSuchPort0") == 1 and "Errno" not in line
    assert "`exmor ports`" in line


def test_a_file_that_is_not_a_serial_port_is_named_as_such():
    out = run("calibrate", "--port", "/dev/null", "--out", "x.toml")
    assert out.returncode == 2
    assert out.stderr.strip() == ("exmor calibrate: cannot open /dev/null: not a serial port; "
                                  "`exmor ports` lists this machine's serial ports")


def test_a_screenshot_under_a_file_is_refused_before_the_run(tmp_path):
    (tmp_path / "notes").write_text("a file where a folder would be\n")
    shot = tmp_path / "notes" / "x.png"
    for command in (["gui", "--run-for", "1"], ["replay", str(tmp_path / "run.csv")]):
        out = run(*command, "--screenshot", str(shot))
        assert out.returncode == 2, command
        assert (f"--screenshot {shot}: {shot.parent} is a file, not a folder"
                in out.stderr), out.stderr


def test_a_screenshot_replaces_no_picture_that_exmor_did_not_write(tmp_path):
    photo = tmp_path / "room.jpg"
    photo.write_bytes(b"\xff\xd8\xff\xe0\x00\x10JFIF\x00" + bytes(64))  # a camera's
    for command in (["gui", "--run-for", "1"], ["replay", str(tmp_path / "run.csv")]):
        out = run(*command, "--screenshot", str(photo))
        assert out.returncode == 2, command
        assert (f"--screenshot {photo}: is not a JPEG picture ExmoR wrote (it is a JPEG "
                "picture without ExmoR's mark") in out.stderr, out.stderr
    assert photo.read_bytes().startswith(b"\xff\xd8\xff\xe0\x00\x10JFIF")


def test_a_screenshot_needs_a_picture_suffix(tmp_path):
    out = run("gui", "--screenshot", str(tmp_path / "x.gif"))
    assert out.returncode == 2 and ".png" in out.stderr


def test_a_bad_goal_for_the_window_is_a_message_not_a_traceback(tmp_path):
    out = run("gui", "--goal", "300", "--screenshot", str(tmp_path / "x.png"))
    assert out.returncode == 2
    assert "exmor gui: --goal: a goal is" in out.stderr and "Traceback" not in out.stderr


def test_a_window_picture_of_a_link_that_did_not_open_is_refused(tmp_path):
    shot = tmp_path / "x.png"
    out = run("gui", "--port", "/dev/ttyNoSuchPort0", "--screenshot", str(shot))
    assert out.returncode == 2
    assert "exmor gui: cannot open /dev/ttyNoSuchPort0: no such device" in out.stderr
    assert not shot.exists()


def test_bad_arguments_exit_2_and_a_failed_run_exits_1(tmp_path):
    assert run("run", "--no-such-option").returncode == 2
    assert run("run", "--max-time", "-1").returncode == 2
    assert run("check", str(tmp_path / "missing.rules")).returncode == 1  # as a broken file
    failed = run("run", "--port", "ksim://?disconnect=20", "--max-time", "5")
    assert failed.returncode == 1
    assert failed.stdout.startswith("error:")


def test_calibrate_refuses_an_out_place_under_a_file_before_measuring(tmp_path):
    (tmp_path / "notes").write_text("a file where a folder would be\n")
    out = run("calibrate", "--out", str(tmp_path / "notes" / "p.toml"), "--samples", "1")
    assert out.returncode == 2 and "Traceback" not in out.stderr
    assert f"--out {tmp_path / 'notes' / 'p.toml'}: {tmp_path / 'notes'} is a file" in out.stderr
    assert "Press Enter" not in out.stdout


@pytest.mark.parametrize(("distances", "reason"), [
    ("10,100000", "the calibration arena is 695 mm deep; give distances within the sensors' "
                  "reach"),  # said "the body would touch it", and exit 1 after measuring
    ("1,2", "the body would touch it; start the distances farther out")])
def test_calibrate_refuses_distances_the_twin_cannot_take_before_measuring(
        tmp_path, distances, reason):
    out = run("calibrate", "--distances", distances, "--out", str(tmp_path / "p.toml"))
    assert out.returncode == 2 and not (tmp_path / "p.toml").exists()
    far = distances.split(",")[0 if distances == "1,2" else 1]
    assert out.stderr == (f"exmor calibrate: --distances: sensor 0 cannot get {far} mm from "
                          f"the wall: {reason}\n")


def test_calibrate_creates_a_missing_out_folder_as_every_output_does(tmp_path):
    target = tmp_path / "profiles" / "new" / "p.toml"
    out = run("calibrate", "--out", str(target), "--samples", "1", "--distances", "10,40")
    assert out.returncode == 0, out.stderr
    from exmor.calibration import load_profile

    assert load_profile(target).sensors[0].distances == (10.0, 40.0)


def test_calibrate_replaces_a_profile_but_not_the_options_file_named_by_mistake(tmp_path):
    # `--out options.toml` replaced a class's options (its named values) with a profile
    options = tmp_path / "options.toml"
    options.write_text("[names.ir]\nclose = 40\n")
    out = run("calibrate", "--out", str(options), "--samples", "1", "--distances", "10,40")
    assert out.returncode == 2 and "Press Enter" not in out.stdout
    assert (f"--out {options}: is not a calibration profile (it begins "
            "'[names.ir]')") in out.stderr
    assert options.read_text() == "[names.ir]\nclose = 40\n"
    profile = tmp_path / "p.toml"
    for distances in ("10,40", "10,20,40"):  # a profile is measured again in its place
        out = run("calibrate", "--out", str(profile), "--samples", "1", "--distances", distances)
        assert out.returncode == 0, out.stderr
    from exmor.calibration import load_profile

    assert load_profile(profile).sensors[0].distances == (10.0, 20.0, 40.0)


# -- a command loads its own modules, not every command's ------------------------------------

_LOADED = ("import sys\nfrom exmor.cli import main\ntry:\n    code = main(sys.argv[1:])\n"
           "except SystemExit as stop:\n    code = stop.code\n"
           "print('MODULES', ' '.join(sorted(sys.modules)))\nraise SystemExit(code)")


def loaded_by(*args: str) -> set[str]:
    """The modules `exmor ARGS` has loaded when it ends."""
    out = subprocess.run([sys.executable, "-c", _LOADED, *args], capture_output=True,
                         text=True, cwd=ROOT, timeout=60)
    assert out.returncode == 0, out.stderr
    return set(out.stdout.rsplit("MODULES ", 1)[1].split())


def test_help_lists_every_command_and_loads_none_of_them():
    out = run("--help")
    for name in ("ports", "check", "run", "compare", "calibrate", "twin", "gui", "replay"):
        assert f"    {name} " in out.stdout
    modules = loaded_by("--help")
    assert "exmor.cli" in modules
    assert not {m for m in modules if m.startswith(("exmor.commands.", "numpy"))}


def test_check_loads_neither_the_twin_nor_the_other_commands():
    modules = loaded_by("check", str(ROOT / "examples" / "rules" / "avoid.rules"))
    assert "exmor.commands.check" in modules and "exmor.rules" in modules
    assert not {m for m in modules if m.startswith(("exmor.khepera.twin", "exmor.commands.run",
                                                    "exmor.commands.compare", "PySide6"))}


def test_run_loads_neither_compare_nor_calibrate():
    modules = loaded_by("run", "--max-time", "0.2", "--json")
    assert "exmor.khepera.twin" in modules
    assert not {m for m in modules if m.startswith(("exmor.commands.compare",
                                                    "exmor.session.compare",
                                                    "exmor.commands.calibrate", "PySide6"))}


# -- a signal after the command is done does not change how the process ends ----------------

_LATE_SIGNAL = ("import atexit, os, signal, sys\n"
                "atexit.register(lambda: os.kill(os.getpid(), signal.SIGINT))  # runs last\n"
                "sys.argv = ['exmor', *sys.argv[1:]]\n"
                "from exmor.cli import entry\nraise SystemExit(entry())")


def test_ctrl_c_while_the_process_shuts_down_keeps_the_commands_exit_status(tmp_path):
    """The user presses Ctrl-C once more while `exmor` exits: its status stays the
    command's (here 1, a file with an error), with no KeyboardInterrupt on stderr."""
    bad = tmp_path / "bad.rules"
    bad.write_text("0: ir9<far; v=0, phi=0\n")
    out = subprocess.run([sys.executable, "-c", _LATE_SIGNAL, "check", str(bad)],
                         capture_output=True, text=True, cwd=ROOT, timeout=60)
    assert out.returncode == 1, out.stderr
    assert "bad.rules:1:" in out.stdout
    assert "KeyboardInterrupt" not in out.stderr and "Traceback" not in out.stderr


# -- file names: an empty one, or one that names a folder, is refused by the option's name --

@pytest.mark.parametrize("argv, option, says", [
    (["run", "--log", ""], "--log", "an empty file name"),
    (["run", "--log", "."], "--log", "'.' is a folder"),
    (["run", "--log", "/"], "--log", "'/' is a folder"),  # was a traceback (sidecar name)
    (["run", "--world", ""], "--world", "an empty file name"),  # was "." is a directory
    (["run", "--goal-controller", "", "--goal", "100,0"], "--goal-controller", "empty"),
    (["compare", "a.rules", "--csv", ""], "--csv", "an empty file name"),  # was a traceback
    (["compare", "a.rules", "--csv", "/"], "--csv", "'/' is a folder"),
    (["compare", "a.rules", "--logs", ""], "--logs", "an empty file name"),  # filled "."
    (["compare", ""], "FILE", "an empty file name"),
    (["calibrate", "--out", "."], "--out", "'.' is a folder"),
    (["replay", ""], "log", "an empty file name"),
    (["check", "--names", "", "a.rules"], "--names", "an empty file name"),  # was ignored
    (["gui", "--world", ""], "--world", "an empty file name"),
])
def test_a_file_option_without_a_file_name_is_refused_by_its_name(argv, option, says, capsys):
    with pytest.raises(SystemExit) as stopped:
        main(argv)
    assert stopped.value.code == 2
    err = capsys.readouterr().err
    assert f"argument {option}: " in err and says in err, err


def test_check_says_an_empty_file_name_is_one_and_checks_the_other_files():
    out = run("check", "", "examples/rules/avoid.rules")
    assert out.returncode == 1
    assert "an empty file name" in out.stdout + out.stderr
    assert "Is a directory" not in out.stdout + out.stderr
    assert "avoid.rules: ok" in out.stdout


def test_a_reader_gone_or_a_full_disk_on_stdout_is_no_traceback():
    # `exmor run --json | head`, `exmor ports > /dev/full`: tracebacks (BrokenPipeError,
    # OSError) at the interpreter's last flush, exit 1 either way
    with open("/dev/full", "w") as full:
        out = subprocess.run([sys.executable, "-m", "exmor", "run", "--max-time", "0.2",
                              "--json"], stdout=full, stderr=subprocess.PIPE, text=True,
                             cwd=ROOT, timeout=120)
    assert out.returncode == 1
    assert out.stderr == "exmor: the output could not be written: No space left on device\n"
    with open("/dev/full", "w") as full:  # (a print that fails at once, inside the command)
        out = subprocess.run([sys.executable, "-m", "exmor", "ports"], stdout=full,
                             stderr=subprocess.PIPE, text=True, cwd=ROOT, timeout=120)
    assert out.returncode == 1
    assert out.stderr == "exmor: the output could not be written: No space left on device\n"
    reader = subprocess.Popen([sys.executable, "-m", "exmor", "check", *["examples/rules"] * 400],
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, cwd=ROOT)
    reader.stdout.read(10)
    reader.stdout.close()  # the reader goes, as `head` does (the rest is beyond any pipe)
    assert reader.wait(timeout=120) == 141
    assert reader.stderr.read() == b""
    reader.stderr.close()
