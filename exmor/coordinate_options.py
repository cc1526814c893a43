"""Command-line options whose values are coordinates, such as `--goal -200,200`.

argparse reads every word that starts with "-" as an option unless it is a plain negative
number ("-5", "-.5"), so a goal behind the start and to the left, "-200,200", was refused
with "expected one argument". `ExmorArgumentParser` also reads a comma-separated list of
numbers as a value, wherever it stands; `number_list` checks such a value for options that
take several of them, so that a file name after `--goals` is not swallowed silently.
"""

from __future__ import annotations

import argparse
import difflib
import math
import re
from typing import NoReturn

_NUMBER = r"[-+]?(?:(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][-+]?\d+)?|inf(?:inity)?|nan)"
NUMBER_LIST = re.compile(rf"{_NUMBER}(?:,{_NUMBER})*", re.IGNORECASE)
"""Also "-inf" and "nan": they are values (refused as not finite by the option's type with
a message naming it), not unknown options."""


def looks_like_numbers(word: str) -> bool:
    """Whether `word` is numbers separated by commas ("-200,200", "-1.5,3,-90", "-7")."""
    return NUMBER_LIST.fullmatch(word) is not None


class ExmorArgumentParser(argparse.ArgumentParser):
    """An ArgumentParser for which "-200,200" is a value, not an unknown option, and whose
    usage errors say which choice or option a mistyped one most likely meant.

    Subparsers made with `add_subparsers()` are of the same class, so every command of
    `exmor` gets the rule; none of our options is spelled like a number, so no option is
    hidden by it.
    """

    def _parse_optional(self, arg_string):  # type: ignore[override]  # argparse's hook
        if looks_like_numbers(arg_string):
            return None  # a positional word: the value of the option before it
        return super()._parse_optional(arg_string)

    def parse_args(self, args=None, namespace=None):  # type: ignore[override]
        # argparse's own, but keeping the command chosen, so that an unknown option is
        # matched against that command's options only
        parsed, extras = self.parse_known_args(args, namespace)
        if extras:
            self._command = getattr(parsed, "command", None)
            self.error(f"unrecognized arguments: {' '.join(extras)}")
        return parsed

    def error(self, message: str) -> NoReturn:
        super().error(message + self._meant(message))

    def _meant(self, message: str) -> str:
        """"; did you mean 'goal'?" for `--level Goal`, `--robot epuk`, `--gaol`: argparse
        (before Python 3.14) names the choices, or only the word, and leaves the looking
        to the student."""
        choice = _INVALID_CHOICE.match(message)
        if choice is not None:
            word, choices = choice.group(1), re.findall(r"'([^']*)'", choice.group(2))
            folded = [c for c in choices if c.lower() == word.lower().replace("_", "-")]
            close = folded or difflib.get_close_matches(word, choices, n=1, cutoff=0.6)
            return f"; did you mean {close[0]!r}?" if close else ""
        unknown = _UNRECOGNIZED.match(message)
        if unknown is None:
            return ""
        # compared without their dashes, which every option shares
        options = {name[2:] for parser in self._all_parsers() for action in parser._actions
                   for name in action.option_strings if name.startswith("--")}
        for word in unknown.group(1).split():
            if word.startswith("--"):
                close = difflib.get_close_matches(word[2:].split("=")[0], sorted(options),
                                                  n=1, cutoff=0.7)
                if close:
                    return f"; did you mean --{close[0]}?"
        return ""

    def _all_parsers(self) -> list[argparse.ArgumentParser]:
        """This parser and the chosen command's, or every command's when none is known (an
        unknown option is refused by the top parser)."""
        found: list[argparse.ArgumentParser] = [self]
        command = getattr(self, "_command", None)
        for action in self._actions:
            if isinstance(action, argparse._SubParsersAction):
                chosen = action.choices.get(command) if command else None
                found += [chosen] if chosen is not None else list(action.choices.values())
        return found


_INVALID_CHOICE = re.compile(r"argument \S+: invalid choice: '(.*)' \(choose from (.*)\)$")
_UNRECOGNIZED = re.compile(r"unrecognized arguments: (.*)$")


def number_list(word: str) -> str:
    """argparse `type=` for coordinates, e.g. one goal of `--goals X,Y[,H] …`: the word
    itself when it is finite numbers separated by commas, else a usage error naming it."""
    compact = word.replace(" ", "")
    if not looks_like_numbers(compact):
        raise argparse.ArgumentTypeError(
            f"{word!r} is not numbers separated by commas, like 300,-200 or -150,200,90 "
            "(put file names before the option, or after --)")
    if not all(math.isfinite(float(part)) for part in compact.split(",")):
        raise argparse.ArgumentTypeError(f"{word!r}: every number must be finite "
                                         "(not nan, inf or beyond 1.8e308)")
    return word


def finite_number(word: str) -> float:
    """argparse `type=` for a number option (`--max-time`, `--cell`): refuses NaN and the
    infinities (and 1e999, which is one), which would make a time limit that never comes;
    argparse names the option in its message."""
    try:
        value = float(word)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{word!r} is not a number") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"{word!r} is not a finite number")
    return value


def whole_number(low: int, what: str = ""):
    """argparse `type=` for a whole-number option at least `low` (`--seed`, `--baud`): a
    usage error naming the option, where a negative seed failed inside the twin ("the
    Khepera I twin cannot be opened: expected non-negative integer") and a negative baud
    rate with a traceback."""
    def parse(word: str) -> int:
        try:
            value = int(word)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{word!r} is not a whole number") from None
        if value < low:
            raise argparse.ArgumentTypeError(f"{word!r}: {what or 'it'} must be at least {low}")
        return value

    parse.__name__ = "whole number"  # what argparse calls it in a message
    return parse
