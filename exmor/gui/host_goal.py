"""The host's goal: the one the user set, refused on the twin where the robot cannot stand
(`HostGoal`, a part of `SessionHost`)."""

from __future__ import annotations

from exmor.behaviours.percept import Goal
from exmor.session.experiment import twin_goal_problem
from exmor.session.loop_commands import SetGoal


class HostGoal:
    """The goal of `SessionHost`; its state is the host's."""

    @property
    def goal(self) -> Goal | None:
        return self.experiment.goal

    def goal_problem(self, goal: Goal | None = None) -> str | None:
        """Why the twin refuses `goal` (default: the current one) for the goal level of
        this session: outside the arena, or the robot would overlap an obstacle there.
        None when it is fine, when no goal level runs, and on a real robot."""
        session, built = self._session, self.built
        if session is None or built is None:
            return None
        return twin_goal_problem(session.link, built, goal if goal is not None else self.goal,
                                 session.start_world_pose)

    def set_goal(self, goal: Goal) -> str | None:
        """The goal, taken over at once by a running goal level. On the twin a goal the
        robot cannot stand on is not taken: the window says why, and so does the result
        (None when the goal was taken)."""
        refused = self.goal_problem(goal)
        if refused is not None:
            self.error.emit(f"goal refused: {refused}")
            return refused
        self._set_experiment(goal=goal)
        if self._session is not None:
            self._ask(SetGoal(goal))
        self.goal_changed.emit()
        self.message.emit(goal_words(goal))
        return None


def goal_words(goal: Goal) -> str:
    """The goal for the status bar: how far ahead and to which side, and its heading."""
    ahead = f"{goal.x:.0f} mm ahead" if goal.x >= 0 else f"{-goal.x:.0f} mm behind"
    side = f"{goal.y:.0f} mm left" if goal.y >= 0 else f"{-goal.y:.0f} mm right"
    heading = "any heading" if goal.heading_deg is None else f"heading {goal.heading_deg:.0f}° ccw"
    return f"goal: {ahead}, {side}, {heading}"
