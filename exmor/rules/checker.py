"""What a parsed rule file means: variables, named values, jumps, reachability.

The checker reports every problem it finds, in the student's words: a sensor that does not
exist, a named value of the wrong kind (`fast` is a speed, `ir0` a distance), a jump that
goes backwards (a decision tree cannot loop), a rule no path reaches. It is given the
variables the level offers, so a goal variable in a level without a goal is an error here,
before the program runs, and never a missing input at tick time.

Warnings point at what runs but does not do what it says: an outcome beyond what the
wheels drive (`v=9999`), named values that contradict their words (`near` farther than
`close`, from an options file), a test that can never hold, a rule no path reaches, a
header naming a level that does not exist.
"""

from __future__ import annotations

import difflib
import re
from collections.abc import Collection, Iterable

from exmor.language.diagnostics import ERROR, WARNING, Diagnostic, has_errors, show
from exmor.language.limits import DEFAULT_LIMITS, OutputLimits
from exmor.language.name_order import name_contradictions
from exmor.language.names import NamedValues
from exmor.language.text import format_number, keyboard_form
from exmor.language.syntax import NameRef, Number, Span, Value
from exmor.language.vocabulary import (CATEGORIES, GOAL_VARIABLES, LEVELS_WITH_GOAL, OUTPUTS,
                                       SENSOR_COUNT, SENSOR_FAMILIES, VARIABLES)
from exmor.rules.parser import FLIPPED
from exmor.rules.paths import follow_paths, test_text
from exmor.rules.syntax import Act, Jump, Rule, RulesFile

_NUMBERED = re.compile(r"(ir|amb|raw)([0-9]+)\Z")
_GOAL_LEVELS = [name for name, goal in LEVELS_WITH_GOAL.items() if goal]
_LEVELS_WITH_A_GOAL = ", ".join(_GOAL_LEVELS[:-1]) + " and " + _GOAL_LEVELS[-1]


def check(syntax: RulesFile, names: NamedValues, *, available: Collection[str] | None = None,
          level: str | None = None, limits: OutputLimits = DEFAULT_LIMITS) -> list[Diagnostic]:
    """Every problem of meaning in `syntax`. `available`: the variables the level offers
    (None: all); `level`: its name, for the messages; `limits`: what the wheels drive."""
    return _Checker(syntax, names, available, level, limits).run()


def _suggest(word: str, candidates: Iterable[str]) -> str | None:
    """`did you mean …?` from the closest candidates, or None."""
    pool = list(dict.fromkeys(candidates))
    meant = keyboard_form(word)
    if meant in pool:
        return f"did you mean `{meant}`?"
    lowered = [c for c in pool if c.lower() == word.lower()]
    close = lowered or difflib.get_close_matches(word, pool, n=3, cutoff=0.6)
    if not close:
        return None
    return "did you mean " + " or ".join(f"`{c}`" for c in close) + "?"


def _written(value: Value, category: str) -> str:
    return f"{category}={value.text if isinstance(value, Number) else value.word}"


def _a(noun: str) -> str:
    return ("an " if noun[:1] in "aeiou" else "a ") + noun


class _Checker:
    def __init__(self, syntax: RulesFile, names: NamedValues,
                 available: Collection[str] | None, level: str | None,
                 limits: OutputLimits) -> None:
        self.syntax = syntax
        self.names = names
        self.limits = limits
        self.uses: dict[tuple[str, str], Span] = {}  # first use of each named value
        self.available = frozenset(VARIABLES) if available is None else frozenset(available)
        self.level = level
        self.found: list[Diagnostic] = []

    def problem(self, span: Span, code: str, message: str, hint: str | None = None,
                severity: str = ERROR) -> None:
        self.found.append(Diagnostic(self.syntax.source, span.line, span.col, span.end_col,
                                     severity, message, hint, code))

    def run(self) -> list[Diagnostic]:
        rules = self.syntax.rules
        if not rules and not self.syntax.broken_lines:
            self.problem(Span(1, 1, 2), "no-rules", "the file contains no rules",
                         "a rule looks like `0: ir0<close; v=0, phi=r_slow`")
            return self.found
        first_of: dict[int, Rule] = {}
        for rule in rules:
            if rule.number in first_of:
                self.problem(rule.number_span, "duplicate-rule",
                             f"rule {rule.number} is defined twice",
                             f"first on line {first_of[rule.number].span.line}; "
                             "give each rule its own number")
            else:
                first_of[rule.number] = rule
        numbers = set(first_of) | set(self.syntax.broken_numbers)
        for rule in rules:
            self.check_rule(rule, numbers)
        if first_of and not self.syntax.broken_lines:
            self.check_reachable(first_of)
        self.check_names_used()
        for rule in rules:
            self.check_split_command(rule)
        if first_of and not has_errors(self.found) and not self.syntax.broken_lines:
            self.check_paths(first_of)
        return self.found

    # -- one rule ------------------------------------------------------------------------

    def check_rule(self, rule: Rule, numbers: set[int]) -> None:
        for test in rule.tests:
            if self.value_first(test.variable, test.op, test.value, test.variable_span):
                continue
            category = self.readable(test.variable, test.variable_span)
            self.check_value(test.value, category, test.variable)
        for outcome in rule.outcomes():
            if isinstance(outcome, Jump):
                self.check_jump(rule, outcome, numbers)
            elif isinstance(outcome, Act):
                self.check_act(outcome)

    def value_first(self, word: str, op: str, value: Value, span: Span) -> bool:
        """`far>ir0`: a named value on the left and a variable on the right."""
        if (word not in VARIABLES and self.names.categories_of(word)
                and isinstance(value, NameRef) and value.word in VARIABLES):
            self.problem(span, "value-first", "a test starts with the variable",
                         f"write `{value.word}{FLIPPED[op]}{word}`")
            return True
        return False

    def readable(self, name: str, span: Span) -> str | None:
        """The category of variable `name`, after reporting if it cannot be read here."""
        variable = VARIABLES.get(name)
        if variable is None:
            self.unknown_variable(name, span)
            return None
        if name not in self.available:
            where = f"level `{self.level}`" if self.level else "this level"
            if name in GOAL_VARIABLES:
                self.problem(span, "goal-variable",
                             f"`{name}` is {variable.meaning}, but {where} has no goal",
                             f"goal variables work in the levels {_LEVELS_WITH_A_GOAL}")
            else:
                self.problem(span, "not-available", f"{where} does not offer `{name}`")
        return variable.category

    def unknown_variable(self, name: str, span: Span) -> None:
        numbered = _NUMBERED.match(name)
        if numbered and (len(numbered.group(2)) > 2 or int(numbered.group(2)) >= SENSOR_COUNT):
            prefix = numbered.group(1)
            family = SENSOR_FAMILIES[prefix]
            self.problem(span, "no-such-sensor", f"there is no sensor `{name}`",
                         f"{family} are `{prefix}0`..`{prefix}{SENSOR_COUNT - 1}`")
            return
        if self.names.categories_of(name):
            self.problem(span, "unknown-variable",
                         f"`{name}` is a named value, but a test starts with a variable",
                         "a test looks like `ir0<close`")
            return
        self.problem(span, "unknown-variable", f"unknown variable {show(name)}",
                     _suggest(name, VARIABLES)
                     or "the variables are ir0..ir7, amb0..amb7, raw0..raw7, "
                        "rho, alpha, beta, v and phi")

    def check_value(self, value: Value, category: str | None, variable: str,
                    setting: bool = False) -> None:
        """A named value must exist in the category of the variable it meets."""
        if not isinstance(value, NameRef):
            return
        word, span = value.word, value.span
        if word in VARIABLES:
            verb = "set to" if setting else "compared with"
            self.problem(span, "variable-as-value", f"`{variable}` is {verb} the variable "
                         f"`{word}`", "use a number or a named value here")
            return
        if category is None:  # the variable is unknown: only say if the word means nothing
            if not self.names.categories_of(word):
                self.problem(span, "unknown-name", f"unknown named value {show(word)}",
                             _suggest(word, self.names.all_names()))
            return
        if self.names.get(category, word) is not None:
            self.uses.setdefault((category, word), span)
            return
        wanted = CATEGORIES[category]
        elsewhere = self.names.categories_of(word)
        examples = ", ".join(self.names.names(category)) or "none defined"
        if elsewhere:
            this = CATEGORIES[elsewhere[0]].noun
            self.problem(span, "category-mismatch",
                         f"`{word}` is {_a(this)}, but `{variable}` is {_a(wanted.noun)}",
                         f"{wanted.plural} are: {examples}")
            return
        self.problem(span, "unknown-name", f"unknown named value {show(word)}",
                     _suggest(word, self.names.names(category))
                     or f"{wanted.plural} are: {examples}")

    def check_act(self, act: Act) -> None:
        seen: set[str] = set()
        for assignment in act.assignments:
            output, span = assignment.output, assignment.output_span
            if output not in OUTPUTS:
                if output in VARIABLES:
                    message = f"`{output}` can only be read, not set"
                else:
                    message = f"{show(output)} cannot be set"
                hint = _suggest(output, OUTPUTS) if output not in VARIABLES else None
                self.problem(span, "not-an-output", message,
                             hint or "an outcome sets only `v`, the speed in mm/s, "
                                     "and `phi`, the turn rate in deg/s")
                self.check_value(assignment.value, None, output, setting=True)
                continue
            if output in seen:
                self.problem(span, "set-twice", f"`{output}` is set twice in this outcome")
            seen.add(output)
            self.check_value(assignment.value, output, output, setting=True)
        self.check_limits(act)

    def check_limits(self, act: Act) -> None:
        """Warn when the wheels cannot drive what an outcome asks for."""
        command = {"v": 0.0, "phi": 0.0}
        spans: dict[str, Span] = {}
        written = {"v": "0", "phi": "0"}  # as the file has them (99999999999999999999)
        for assignment in act.assignments:
            if assignment.output not in command:
                return
            value = assignment.value
            number = (value.value if isinstance(value, Number)
                      else self.names.get(assignment.output, value.word))
            if number is None:
                return
            command[assignment.output] = number
            written[assignment.output] = (value.text if isinstance(value, Number)
                                          else format_number(number))
            end = value.span.end_col if value.span.line else assignment.output_span.end_col
            spans[assignment.output] = Span(assignment.output_span.line,
                                            assignment.output_span.col, end)
        v, phi = command["v"], command["phi"]
        share = self.limits.excess(v, phi)
        if share is None:
            return
        limits = self.limits
        unit = (limits.limit_note
                or f"motor.speed_limit is {limits.speed_limit} units in the options")
        wv, wphi = written["v"], written["phi"]

        def scaled(x: float) -> str:  # what the robot drives instead, whole (-0 as 0)
            return format_number(float(round(x * share)))

        if phi == 0.0 and "v" in spans:
            self.problem(spans["v"], "beyond-limit",
                         f"the wheels drive at most {limits.max_speed:.0f} mm/s, not {wv}",
                         f"{unit}; the robot drives at {scaled(v)} mm/s", severity=WARNING)
        elif v == 0.0 and "phi" in spans:
            self.problem(spans["phi"], "beyond-limit",
                         f"the wheels turn the robot on the spot at most "
                         f"{limits.max_turn:.0f} deg/s, not {wphi}",
                         f"{unit}; it turns at {scaled(phi)} deg/s", severity=WARNING)
        else:
            self.problem(act.span, "beyond-limit",
                         f"the wheels cannot drive v={wv} and phi={wphi} at once: "
                         f"the outer wheel would need {limits.fastest_wheel(v, phi):.0f} units",
                         f"{unit}; the robot drives the same curve at {share:.0%} of it, "
                         f"v={scaled(v)}, phi={scaled(phi)}", severity=WARNING)

    def check_jump(self, rule: Rule, jump: Jump, numbers: set[int]) -> None:
        target = jump.target
        if target not in numbers:
            known = ", ".join(str(n) for n in sorted(numbers)[:12])
            known += ", …" if len(numbers) > 12 else ""
            self.problem(jump.span, "missing-rule", f"there is no rule {target} to jump to",
                         f"the rules are {known}")
        elif target == rule.number:
            self.problem(jump.span, "jump-back", f"rule {target} jumps to itself",
                         "a decision tree cannot loop: jump to a higher rule number")
        elif target < rule.number:
            self.problem(jump.span, "jump-back",
                         f"rule {rule.number} jumps back to rule {target}",
                         "a decision tree cannot loop: jump to a higher rule number")

    def check_split_command(self, rule: Rule) -> None:
        """`0: ir0<far; v=0; phi=r_slow`: one command split over both outcomes, most
        likely, as `;` separates the outcomes and `,` joins what one outcome sets."""
        then, otherwise = rule.then, rule.otherwise
        if not (isinstance(then, Act) and isinstance(otherwise, Act)):
            return
        if [a.output for a in then.assignments] != ["v"] or \
                [a.output for a in otherwise.assignments] != ["phi"]:
            return
        joined = f"{_written(then.assignments[0].value, 'v')}, " \
                 f"{_written(otherwise.assignments[0].value, 'phi')}"
        self.problem(otherwise.span, "split-command",
                     f"rule {rule.number} sets only `v` when its condition holds and only "
                     "`phi` when it does not",
                     f"`;` separates the two outcomes; to set both when the condition "
                     f"holds, join outputs with `,`: `{joined}`", severity=WARNING)

    def check_names_used(self) -> None:
        """Warn at the first use of named values that contradict each other."""
        for contradiction in name_contradictions(self.names):
            spans = [self.uses[(contradiction.category, name)] for name in contradiction.names
                     if (contradiction.category, name) in self.uses]
            if spans:
                self.problem(min(spans), "name-contradiction",
                             f"the named values contradict their words: "
                             f"{contradiction.message}",
                             f"{contradiction.promise}; change them in the options, "
                             f"names.{contradiction.category}", severity=WARNING)

    # -- the whole tree ------------------------------------------------------------------

    def check_paths(self, rules: dict[int, Rule]) -> None:
        """Tests that can never hold on any path to their rule, and the rules only such
        tests lead to (those no jump leads to at all are reported already)."""
        facts = follow_paths(rules, self.names, self.limits.sensor_max)
        if not facts.complete:
            return
        for never in facts.never:
            test = never.test
            end = test.value.span.end_col if test.value.span.line else test.op_span.end_col
            span = Span(test.variable_span.line, test.variable_span.col, end)
            self.problem(span, "never-holds",
                         f"{test_text(test, self.names)} can never hold here, so rule "
                         f"{never.rule.number}'s third part is never taken", never.reason,
                         severity=WARNING)
        known_unreachable = {d.line for d in self.found if d.code == "unreachable"}
        for number in sorted(set(rules) - facts.reached):
            rule = rules[number]
            if rule.number_span.line in known_unreachable:
                continue
            self.problem(rule.number_span, "unreachable", f"no path reaches rule {number}",
                         "the only jumps to it follow a test that can never hold",
                         severity=WARNING)

    def check_reachable(self, rules: dict[int, Rule]) -> None:
        start = min(rules)
        reached, todo = {start}, [start]
        while todo:
            for outcome in rules[todo.pop()].outcomes():
                if (isinstance(outcome, Jump) and outcome.target in rules
                        and outcome.target not in reached):
                    reached.add(outcome.target)
                    todo.append(outcome.target)
        for number in sorted(set(rules) - reached):
            rule = rules[number]
            self.problem(rule.number_span, "unreachable", f"no path reaches rule {number}",
                         f"evaluation starts at rule {start} and only jumps lead on",
                         severity=WARNING)
