"""Which robot a run drives, wherever the user picks it, and how its records name it.

The options file's `robot.model` is the standing choice; a command's `--robot` and the
window's connect dialog override it for one run (`choose_robot`). A `ksim://` URL names
the twin's robot itself: it must be the run's, since the driver speaks the run's robot's
protocol and counts in its units (`twin_url`).

Records name the robot by model and title (`robot_json`). Outputs older than the robot
profiles (`exmor run --json`, compare's CSV files) name it only when it is not the Khepera
I, so that their Khepera I results keep their shape: there, as in older run logs, no robot
means the Khepera I.
"""

from __future__ import annotations

import argparse
from typing import Any
from urllib.parse import parse_qsl, urlsplit

from exmor.khepera.ports import CannotOpen
from exmor.khepera.profiles import DEFAULT_ROBOT, PROFILES, RobotProfile, robot_profile
from exmor.session.option_tables import RobotOptions
from exmor.session.options import Options, baud_problem


def add_robot_option(parser: argparse.ArgumentParser, what: str) -> None:
    """`--robot MODEL`: one spelling and one list of models for every command."""
    parser.add_argument("--robot", choices=tuple(PROFILES), default=None,
                        help=f"the robot {what}: {', '.join(PROFILES)} (default: the "
                             "options file's robot.model, else khepera1; docs/robots.md)")


def choose_robot(options: Options, name: str | None) -> Options:
    """`options` driving the robot `name` (None: the options' own). ValueError naming the
    known robots for an unknown one. A wheel base and body radius set in the options were
    measured on their model: another model gets its own, and its usual baud rate unless it
    speaks the one set."""
    if name is None:
        return options
    profile = robot_profile(name)
    if profile.name == options.robot.model:
        return options
    link = options.link
    if baud_problem(link.baud, profile.name) is not None:
        link = link.replace(baud=0)
    return options.replace(robot=RobotOptions(model=profile.name), link=link)


def twin_url(target: str, profile: RobotProfile) -> str:
    """`target` as it is opened for a run driving `profile`'s robot: a `ksim://` URL that
    names no robot gets this one; one that names another is refused (CannotOpen), since
    the twin and the driver would not agree. Anything else is returned as it is."""
    parts = urlsplit(target)
    if parts.scheme != "ksim":
        return target
    named = [value for key, value in parse_qsl(parts.query, keep_blank_values=True)
             if key == "robot"]
    if not named:  # the user's words kept as they were typed, the robot added
        base, _, query = target.partition("?")
        return f"{base}?{'&'.join(q for q in (query, f'robot={profile.name}') if q)}"
    try:
        url_robot = robot_profile(named[-1])
    except ValueError as exc:
        raise CannotOpen(f"cannot open {target}: {exc}") from None
    if url_robot is not profile:
        raise CannotOpen(
            f"{target} is a {url_robot.title} twin, but the robot chosen is the "
            f"{profile.title} ({profile.name}): the twin and the driver would not agree on "
            f"the protocol and the units; choose the {url_robot.title} (--robot "
            f"{url_robot.name}, or the connect dialog's robot), or leave robot= out of the "
            "URL")
    return target


def robot_json(profile: RobotProfile) -> dict[str, str]:
    """The robot as records name it: its model (as --robot spells it) and its title."""
    return {"model": profile.name, "title": profile.title}


def robot_field(profile: RobotProfile) -> dict[str, Any]:
    """{"robot": ...} for a result's JSON, or {} for the Khepera I (see the module)."""
    return {} if profile.name == DEFAULT_ROBOT else {"robot": robot_json(profile)}


def robot_columns(profile: RobotProfile) -> tuple[list[str], list[str]]:
    """The header and the values a CSV row adds for the robot: none for the Khepera I."""
    if profile.name == DEFAULT_ROBOT:
        return [], []
    return ["robot", "robot_title"], [profile.name, profile.title]
