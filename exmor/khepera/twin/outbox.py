"""Bytes the twin has sent, waiting for the moment their last byte arrives at the host."""

from __future__ import annotations

import heapq
import math


class Outbox:
    """A time-ordered queue of (ready time, bytes); equal times keep their sending order.

    `first` is when the next chunk arrives (inf when none is on its way): a port asks it
    several times per command, so it is an attribute, not a call.
    """

    def __init__(self) -> None:
        self._heap: list[tuple[float, int, bytes]] = []
        self._order = 0
        self.first = math.inf

    def put(self, outputs: list[tuple[float, bytes]]) -> None:
        for ready, data in outputs:
            self._order += 1
            heapq.heappush(self._heap, (ready, self._order, data))
        if self._heap:
            self.first = self._heap[0][0]

    def next_ready(self) -> float | None:
        """When the next chunk arrives, or None when nothing is on its way."""
        return self._heap[0][0] if self._heap else None

    def take_ready(self, now: float) -> bytes:
        """Everything that has arrived by `now`, in order."""
        out = b""
        while self._heap and self._heap[0][0] <= now:
            out += heapq.heappop(self._heap)[2]
        self.first = self._heap[0][0] if self._heap else math.inf
        return out

    def clear(self) -> None:
        self._heap.clear()
        self.first = math.inf

    def __bool__(self) -> bool:
        return bool(self._heap)
