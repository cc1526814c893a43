"""The host's controllers: which file each movement level runs, and programs swapped in
while a run goes (`HostControllers`, a part of `SessionHost`)."""

from __future__ import annotations

from pathlib import Path

from exmor.behaviours.controllers import SlotController
from exmor.language import Diagnostic, read_controller_text
from exmor.language_registry import RULES, known_language
from exmor.rules import compile_rules
from exmor.session.experiment import controller_problem, default_rules
from exmor.session.loop_commands import ApplyRules
from exmor.session.state import State


class HostControllers:
    """The controller choices of `SessionHost`; their state is the host's."""

    def controller(self, level: str) -> SlotController | None:
        """The running controller of a movement level whose program the editor can swap:
        a decision tree or a fuzzy controller (both keep it in a slot)."""
        if self._session is None:
            return None
        for lv in self._session.levels:
            if lv.name == level:
                controller = getattr(lv, "controller", None)
                if isinstance(controller, SlotController):
                    return controller
        return None

    def rules_path(self, level: str) -> Path | None:
        """The rule file a level's controller was loaded from (None: none)."""
        return self.experiment.controller_file(level)

    def set_rules_file(self, level: str, path: Path | None) -> list[Diagnostic] | str:
        """Use a controller file for a level (None: the default), swapped in live when it
        is an error-free rule file.

        Returns the diagnostics (nothing changes when one is an error), or the core's
        message when it refuses the file (e.g. a fuzzy controller it cannot run yet).
        """
        if path is not None and known_language(path) is not RULES:
            return self._use_other_controller(level, path)
        effective = path if path is not None or level == "forward" else self._default(level)
        text: str | None = None
        if effective is not None:
            text, problems = read_controller_text(effective)
            if text is None:
                return problems
            result = compile_rules(text, str(effective), names=self.options.names,
                                   level=level)
            if not result.ok:
                return list(result.diagnostics)
        self.choices.applied.pop(level, None)
        self._remember_file(level, path)
        controller = self.controller(level)
        if controller is not None and not RULES.runs(controller):
            controller = None  # another language runs there: the rule file waits for a reset
        if controller is not None and text is not None and effective is not None:
            self._ask(ApplyRules(controller, text, str(effective)))
        else:
            self._take_over_at_reset()
        self.rules_changed.emit(level)
        return []

    @staticmethod
    def _default(level: str) -> Path:
        return default_rules("goal.rules" if level == "goal" else "avoid.rules")

    def _remember_file(self, level: str, path: Path | None) -> None:
        if level == "avoid":
            self._set_experiment(avoid_file=path)
        elif level == "goal":
            self._set_experiment(goal_file=path)
        else:
            self._set_experiment(forward_file=path)

    def _use_other_controller(self, level: str, path: Path) -> list[Diagnostic] | str:
        """A controller that is not a rule file (a fuzzy controller, .fcl): the core
        decides whether it can run it; it then takes over at the next reset."""
        message = controller_problem(self.experiment, level, path)
        if message is not None:  # refused before the link was even opened
            return message
        self.choices.applied.pop(level, None)
        self._remember_file(level, path)
        self._take_over_at_reset()
        self.rules_changed.emit(level)
        return []

    def _take_over_at_reset(self) -> None:
        """A new controller file: a new session now when no run goes, else at the next
        reset (the window says so)."""
        if self.state() in (None, State.IDLE, State.FINISHED):
            self.reset()
        else:
            self.message.emit("the new controller takes over at the next reset")

    def apply_rules(self, level: str, text: str, source: str) -> list[Diagnostic]:
        """Swap a level's running program for `text` between two ticks (only when it has
        no errors; the diagnostics say why not)."""
        controller = self.controller(level)
        if controller is None:
            result = compile_rules(text, source, names=self.options.names, level=level)
            problems = list(result.diagnostics)
            if result.ok:
                problems.append(Diagnostic(source, 0, 0, 0, "error",
                                           f"no {level} level is running to apply this to"))
            return problems
        diagnostics = self._ask(ApplyRules(controller, text, source, level)) or []
        if not any(d.is_error for d in diagnostics):
            self.choices.applied[level] = (text, source)
        return diagnostics
