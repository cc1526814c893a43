"""Small adapters for what the window needs and the core does not offer (yet).

Each function here works around a missing public call of the core; its docstring names
the call the core should offer, so that this module can shrink as the core grows. No Qt.
"""

from __future__ import annotations

from pathlib import Path

from exmor.behaviours.controllers import DecisionTreeController
from exmor.behaviours.levels import ForwardLevel, GoalLevel
from exmor.behaviours.percept import Goal
from exmor.session.experiment import Experiment, ExperimentError, build_session
from exmor.session.options import Options
from exmor.session.session import Session

PROBE_PORT = "<probe: never opened>"
PROBE_GOAL = Goal(300.0, -200.0)


def halt_motors(session: Session) -> None:
    """D,0,0 at once through the session, under its lock; never raises."""
    session.halt()


def start_pose(session: Session) -> tuple[float, float, float] | None:
    """The start frame's origin in the world (x, y mm, heading rad), on the twin only.

    `Session.start_world_pose` is None until the run starts; before that the twin's pose
    is the start pose, since nothing has moved it. The core could give the pose from the
    moment the link is open.
    """
    pose = session.start_world_pose
    if pose is None and session.link.twin is not None:
        pose = session.link.twin.pose
    return pose


def controller_message(experiment: Experiment, level: str, path: Path) -> str | None:
    """Whether the core can make a controller from `path` for `level`: its message when
    it refuses, None when it accepts (asked by building a session whose link is never
    opened: the controllers are made first).

    The core should offer `load_controller_file(path, level, names)` (or
    `controller_kinds()`), so the window can ask without building a session.
    """
    changes = {"avoid": {"level": "avoid", "avoid_file": path},
               "forward": {"level": "forward", "forward_file": path},
               "goal": {"level": "goal", "goal_file": path, "goal": PROBE_GOAL}}[level]
    try:
        build_session(experiment.with_(world=None, port=PROBE_PORT, **changes))
    except ExperimentError as exc:
        return None if PROBE_PORT in str(exc) else str(exc)
    return None  # pragma: no cover - the probe port cannot open


def kind_refusal(experiment: Experiment, level: str, suffix: str) -> str | None:
    """The core's message when it cannot run controllers of a kind (`.fcl`) for a level,
    None when it can."""
    if level not in ("avoid", "forward", "goal"):
        return f"the {level} level has no controller of its own"
    probe = Path(f"<probe>{suffix}")
    message = controller_message(experiment, level, probe)
    if message is None or "not supported" not in message:
        return None  # the core got past the kind (it only missed the probe's file)
    return message.replace(f"{probe}: ", "")


def apply_options_live(session: Session, options: Options,
                       controllers: list[DecisionTreeController]) -> list[str]:
    """Use new options in a running session where that is safe between two ticks: named
    values (re-bound programs), goal tolerances, the forward speed, the motor limit.
    Returns the core's problems (e.g. a program needs a name the new values lack).

    The core should offer `Session.apply_options(options)` saying what it took.
    """
    problems = []
    for controller in controllers:
        problems += [d.render() for d in controller.slot.set_names(options.names)]
    for level in session.levels:
        if isinstance(level, GoalLevel):
            level.distance_tolerance = options.goal.distance_tolerance
            level.heading_tolerance = options.goal.heading_tolerance
        elif isinstance(level, ForwardLevel):
            level.speed = options.forward_speed_mm_s()
    # The loop reads the motor limit from the session's options every tick; the robot's
    # geometry, the link and the loop settings stay as the session was built with them.
    session.options = session.options.replace(motor=options.motor, names=options.names,
                                              goal=options.goal)
    return problems
