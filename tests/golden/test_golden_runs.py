"""The golden runs give today's results: a change to how a run goes must be meant.

When a change is meant to alter them (new physics, new rules), record them again with
`python -m tests.golden.runs --record` and say so in the commit.
"""

from __future__ import annotations

import json

import pytest

from tests.golden.runs import RECORDED, RUNS, run_one

EXPECTED = json.loads(RECORDED.read_text())


def test_every_golden_run_has_a_record():
    assert sorted(EXPECTED) == sorted(RUNS)


@pytest.mark.parametrize("name", sorted(RUNS))
def test_a_golden_run_gives_its_recorded_result(name):
    assert run_one(name) == EXPECTED[name]
