"""Fuzzy controllers from the command line: `exmor check` and `exmor run` take .fcl files."""

import json
import subprocess
import sys

from tests.conftest import ROOT

FUZZY = ROOT / "examples" / "fuzzy"


def exmor(*args):
    return subprocess.run([sys.executable, "-m", "exmor", *args], capture_output=True,
                          text=True, cwd=ROOT, timeout=120)


def test_exmor_check_reads_fcl_and_formats_it(tmp_path):
    out = exmor("check", str(FUZZY / "avoid.fcl"), "--level", "avoid")
    assert out.returncode == 0 and "ok" in out.stdout
    formatted = exmor("check", "--format", str(FUZZY / "goal_approach.fcl"))
    assert formatted.returncode == 0 and "FUNCTION_BLOCK" in formatted.stdout
    copy = tmp_path / "again.fcl"
    copy.write_text(formatted.stdout)
    assert exmor("check", str(copy)).returncode == 0  # the canonical text reads back


def test_exmor_check_positions_an_unsupported_construct(tmp_path):
    bad = tmp_path / "bad.fcl"
    bad.write_text((FUZZY / "avoid.fcl").read_text().replace("METHOD : COG", "METHOD : MM", 1))
    out = exmor("check", str(bad))
    assert out.returncode == 1
    assert f"{bad}:" in out.stdout + out.stderr and "not supported" in out.stdout + out.stderr


def test_exmor_run_drives_with_fuzzy_avoidance_and_goal_approach():
    out = exmor("run", "--avoid", str(FUZZY / "avoid.fcl"), "--goal-controller",
                str(FUZZY / "goal_approach.fcl"), "--goal", "300,-200", "--seed", "1", "--json")
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    assert data["outcome"] == "goal_reached"
    assert data["controllers"]["avoid"]["file"] == "avoid.fcl"
    assert data["controllers"]["goal"]["file"] == "goal_approach.fcl"
