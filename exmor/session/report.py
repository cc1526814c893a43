"""The end of a run in numbers: the result's JSON and the levels' reports.

When a run ends (however it ends) the session hands itself to `end_of_run`, which gathers
what the result says: the outcome, times, poses and, on the twin, the truth beside them;
the stalls, the link's tallies and the escapes; the map's scores (and its file, when one
was asked for); and the report of each level that makes one, the exploration's completed
with the map's scores and the coverage of the reachable free area. A report that fails
never costs the run its result.
"""

from __future__ import annotations

import logging
import math
import time
from typing import TYPE_CHECKING

from exmor.behaviours.abilities import Explores, Reports, every, has
from exmor.behaviours.percept import goal_geometry
from exmor.output_places import holds_earlier_output
from exmor.session.records import Outcome, RunResult
from exmor.session.robot_choice import robot_field
from exmor.session.runlog import write_problem

if TYPE_CHECKING:
    from exmor.session.session import Session

log = logging.getLogger(__name__)

TRULY_THERE_MM = 30.0
"""On the twin, a goal the odometry reached with the true pose farther than this from it
is said to be reached only by the odometry: the wheels turned against an obstacle, or
slipped, and the encoders counted on."""


def end_of_run(session: Session, outcome: Outcome, message: str) -> RunResult:
    """The run's result with every extra; the motors have already been stopped."""
    result = _result(session, outcome, message)
    now = session.last.time if session.last is not None else 0.0
    result.extra["stalls"] = session.stalls.finish(now)
    link_counts = getattr(session.robot, "link_counts", None)  # the driver's tallies
    if link_counts is not None:
        result.extra["link"] = link_counts()
    escape = session.goal_level.escape if session.goal_level is not None else None
    if escape is not None:
        escape.end(now, None, "the run ended")
        result.extra["escapes"] = [e.to_json() for e in escape.episodes]
    if session.map_sink is not None:
        _finish_map(session, result)
    _level_reports(session, result)
    result.extra.update(robot_field(session.options.robot.profile))
    return result


def _result(session: Session, outcome: Outcome, message: str) -> RunResult:
    true_pose = session.last.true_pose if session.last is not None else None
    goal = session.goal
    goal_error = None
    if goal is not None and true_pose is not None:
        geometry = goal_geometry(true_pose, goal)
        heading_error = None
        if goal.heading_deg is not None:
            heading_error = round(_wrap_deg(math.degrees(true_pose.heading) - goal.heading_deg),
                                  2)
        goal_error = {"distance": round(geometry.rho, 2), "heading": heading_error}
    truth = session.truth
    twin = truth.twin is not None
    if outcome is Outcome.GOAL_REACHED and goal_error is not None:
        message += _belief_only(goal_error["distance"], truth.contact_time)
    return RunResult(
        outcome=outcome,
        sim_time=session.clock.now() - session.started_at,
        wall_time=time.perf_counter() - session.started_wall,
        ticks=session.ticks,
        pose=session.odometry.pose,
        true_pose=true_pose,
        path_length=truth.length if twin else None,
        collisions=truth.contacts if twin else None,
        contact_time=truth.contact_time if twin else None,
        goal=goal,
        goal_error=goal_error,
        controllers=session.controllers,
        message=message,
        link_failed=session.link_failed,
    )


def _belief_only(distance: float, contact_time: float) -> str:
    """What the twin knows of a goal the odometry reached: nothing to add when the robot
    is truly there, else how far off it truly is, and whether it pushed against something
    (short enough for the window's status bar)."""
    if distance <= TRULY_THERE_MM:
        return ""
    pushed = f", after pushing {contact_time:.1f} s" if contact_time >= 0.5 else ""
    return f" by the odometry; truly {distance:.0f} mm off{pushed}"


def _finish_map(session: Session, result: RunResult) -> None:
    """Score the map against the twin's truth, and save it when asked."""
    from exmor.maps.export import save_map

    sink = session.map_sink
    out = session.map_settings.out
    try:
        result.extra["map"] = session.truth.map_report(session.map_settings, sink)
        if out is not None and result.ticks == 0 and holds_earlier_output(out):
            result.extra.setdefault("kept", []).append(str(out))  # an empty map over it
        elif out is not None:
            save_map(out, sink.grid_map, sink.path_xy)
            result.extra["map"]["file"] = str(out)
    except OSError as exc:
        failure = f"{exc.filename or out}: the map could not be saved: {write_problem(exc)}"
        log.warning("%s", failure)
        result.extra.setdefault("map", {})["error"] = failure
        result.extra.setdefault("write_failures", []).append(failure)
    except ValueError as exc:
        log.warning("the map could not be scored or saved: %s", exc)
        result.extra.setdefault("map", {})["error"] = str(exc)


def _level_reports(session: Session, result: RunResult) -> None:
    """The report of each level that makes one, under its key."""
    for level in every(session.levels, Reports):
        try:
            report = level.report()
            if has(level, Explores):
                report.update(_exploration_extras(session, level, result))
                result.message += _coverage_words(report)
        except Exception:  # a report must never lose the run's result
            log.exception("the %s level's report failed", level.name)
            continue
        result.extra[level.report_key] = report


def _exploration_extras(session: Session, level: Explores, result: RunResult) -> dict:
    extras: dict = {"coverage": None, "obstacles": None, "map_scores": None}
    if level.finish_time is None:  # ended from outside: time limit, stop
        extras["time"] = round(result.sim_time, 2)
    map_report = result.extra.get("map")
    if map_report:
        extras["map_scores"] = map_report.get("scores")
    extras.update(session.truth.coverage(session.map_sink))
    return extras


def _coverage_words(report: dict) -> str:
    """What the twin knows of an exploration that did not complete: how much of the room
    the map covers all the same (a student sees "incomplete" beside a map that looks done);
    nothing on a real robot, where no one knows."""
    coverage = report.get("coverage")
    if report.get("complete") or coverage is None:
        return ""
    return f"; the map truly covers {coverage:.0%} of the free area"


def _wrap_deg(angle: float) -> float:
    return -((-angle + 180.0) % 360.0 - 180.0)
