"""A lower behaviour's proposal named after the part of the exploration that used it."""

from __future__ import annotations

from exmor.behaviours.levels import Proposal


def labelled(proposal: Proposal, what: str) -> Proposal:
    return Proposal(proposal.command, fired=f"{what}: {proposal.fired}", visited=proposal.visited)
