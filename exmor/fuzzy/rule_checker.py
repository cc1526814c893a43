"""Checks the RULEBLOCK: operators, rule numbers, and every `variable IS term`.

Run by checker.py once the declarations and the FUZZIFY/DEFUZZIFY blocks are known; it
adds its problems to the same list, and warns about inputs no rule tests and outputs no
rule sets.
"""

from __future__ import annotations

from exmor.fuzzy import syntax as s
from exmor.fuzzy.problems import error, suggest, warning
from exmor.language.diagnostics import Diagnostic, show

PAIRS = {"MIN": "MAX", "PROD": "ASUM"}
"""IEC 61131-7 uses AND and OR in de Morgan pairs: AND : MIN with OR : MAX, PROD with ASUM."""

Declared = dict[str, s.Declaration]


class RuleChecker:
    """Checks the rule block of one file into the checker's list of problems."""

    def __init__(self, tree: s.FclFile, problems: list[Diagnostic], inputs: Declared,
                 outputs: Declared, blocks: dict[str, dict[str, s.VariableBlock]]) -> None:
        self.tree = tree
        self.source = tree.source
        self.problems = problems
        self.inputs = inputs
        self.outputs = outputs
        self.blocks = blocks
        self.rules: tuple[s.Rule, ...] = ()

    def error(self, span: tuple[int, int, int], code: str, message: str,
              hint: str | None = None) -> None:
        self.problems.append(error(self.source, span, code, message, hint))

    def run(self) -> tuple[dict[str, str], tuple[s.Rule, ...]]:
        """The operators (defaults filled in) and the rules of the one RULEBLOCK."""
        operators, self.rules = self.rule_block(self.inputs, self.outputs, self.blocks)
        return operators, self.rules

    def rule_block(self, inputs: dict[str, s.Declaration], outputs: dict[str, s.Declaration],
                   blocks: dict[str, dict[str, s.VariableBlock]]
                   ) -> tuple[dict[str, str], tuple[s.Rule, ...]]:
        rule_blocks = self.tree.of_kind(s.RuleBlock)
        for extra in rule_blocks[1:]:
            self.problems.append(error(self.source, extra.span, "not-supported",
                                       "a second RULEBLOCK is not supported",
                                       "put all rules in one RULEBLOCK"))
        if not rule_blocks:
            self.error(self.tree.span, "missing-block", "the function block has no RULEBLOCK")
            return {}, ()
        block = rule_blocks[0]
        operators = self.operators(block)
        seen: dict[int, s.Rule] = {}
        for rule in block.rules:
            if rule.number in seen:
                self.error(rule.span, "duplicate",
                           f"rule {rule.number} is defined twice (first on line "
                           f"{seen[rule.number].span.line})")
            seen.setdefault(rule.number, rule)
            self.condition(rule.condition, inputs, outputs, blocks["FUZZIFY"])
            self.conclusions(rule, inputs, outputs, blocks["DEFUZZIFY"])
            if rule.weight is not None and not 0 <= rule.weight.value <= 1:
                self.error(rule.weight.span, "bad-weight",
                           f"a weight is from 0 to 1, not {rule.weight.text}")
        if not block.rules:
            self.error(block.span, "missing-block", "the RULEBLOCK has no rules")
        return operators, block.rules

    def operators(self, block: s.RuleBlock) -> dict[str, str]:
        given: dict[str, s.Operator] = {}
        for operator in block.operators:
            if operator.operator in given:
                self.error(operator.span, "duplicate",
                           f"{operator.operator} is set twice (first on line "
                           f"{given[operator.operator].span.line})")
                continue
            given[operator.operator] = operator
        and_, or_ = given.get("AND"), given.get("OR")
        if and_ and or_ and PAIRS[and_.algorithm] != or_.algorithm:
            self.error(or_.span, "operator-pair",
                       f"AND : {and_.algorithm} goes with OR : {PAIRS[and_.algorithm]}, "
                       f"not OR : {or_.algorithm}",
                       "IEC 61131-7 pairs AND : MIN with OR : MAX, PROD with ASUM")
        and_name = and_.algorithm if and_ else (
            {v: k for k, v in PAIRS.items()}[or_.algorithm] if or_ else "MIN")
        return {"AND": and_name, "OR": PAIRS[and_name],
                "ACT": given["ACT"].algorithm if "ACT" in given else "MIN",
                "ACCU": given["ACCU"].algorithm if "ACCU" in given else "MAX"}

    def condition(self, condition: s.Condition, inputs: dict[str, s.Declaration],
                  outputs: dict[str, s.Declaration],
                  blocks: dict[str, s.VariableBlock]) -> None:
        if isinstance(condition, (s.And, s.Or)):
            self.condition(condition.left, inputs, outputs, blocks)
            self.condition(condition.right, inputs, outputs, blocks)
        elif isinstance(condition, s.Not):
            self.condition(condition.operand, inputs, outputs, blocks)
        else:
            self.reference(condition.variable, condition.term, inputs, outputs, blocks,
                           "input")

    def conclusions(self, rule: s.Rule, inputs: dict[str, s.Declaration],
                    outputs: dict[str, s.Declaration],
                    blocks: dict[str, s.VariableBlock]) -> None:
        set_here: set[str] = set()
        for conclusion in rule.conclusions:
            name = conclusion.variable.text
            if name in set_here:
                self.error(conclusion.variable.span, "set-twice",
                           f"rule {rule.number} sets {show(name)} twice")
                continue
            set_here.add(name)
            self.reference(conclusion.variable, conclusion.term, outputs, inputs, blocks,
                           "output")

    def reference(self, variable: s.Name, term: s.Name, own: dict[str, s.Declaration],
                  other: dict[str, s.Declaration], blocks: dict[str, s.VariableBlock],
                  role: str) -> None:
        """`variable IS term` in a condition (role "input") or a conclusion ("output")."""
        name = variable.text
        if name not in own:
            if name in other and role == "input":
                self.error(variable.span, "wrong-direction",
                           f"{show(name)} is an output: a condition tests inputs")
            elif name in other:
                self.error(variable.span, "wrong-direction",
                           f"{show(name)} is an input: a rule sets only outputs")
            else:
                section = "VAR_INPUT" if role == "input" else "VAR_OUTPUT"
                self.error(variable.span, "undeclared",
                           f"{show(name)} is not declared as an {role}",
                           suggest(name, own) or f"declare it in {section}")
            return
        block = blocks.get(name)
        if block is None:
            return  # reported as a missing block already
        terms = [t.name.text for t in block.terms]
        if term.text not in terms:
            hint = f"its terms are {', '.join(terms)}" if terms else None
            close = suggest(term.text, terms)
            if close and hint:
                hint = f"{close} {hint}"
            self.error(term.span, "unknown-term",
                       f"{show(name)} has no term {show(term.text)}", hint)

    # -- warnings ------------------------------------------------------------------------

    def unused(self) -> None:
        """Warnings: an input no rule tests, an output no rule sets."""
        inputs, outputs, rules = self.inputs, self.outputs, self.rules
        tested = {t.variable.text for rule in rules for t in _tests(rule.condition)}
        concluded = {c.variable.text for rule in rules for c in rule.conclusions}
        for name, declaration in inputs.items():
            if name not in tested:
                self.problems.append(warning(self.source, declaration.name.span, "unused",
                                             f"no rule tests the input {show(name)}"))
        for name, declaration in outputs.items():
            if name not in concluded:
                self.problems.append(warning(
                    self.source, declaration.name.span, "unused",
                    f"no rule sets the output {show(name)}", "it is always its DEFAULT"))



def _tests(condition: s.Condition) -> list[s.Is]:
    if isinstance(condition, s.Is):
        return [condition]
    if isinstance(condition, s.Not):
        return _tests(condition.operand)
    return _tests(condition.left) + _tests(condition.right)
