"""Compiled texts kept for reuse: the same text, compiled the same way, is compiled once.

`exmor compare` builds a session per trial, and each session compiled its rule files (the
student's, the shipped avoid rules, the escape's wall follower) again: some 8 ms of a
60 ms trial. A compiled program is immutable (re-binding named values makes a new one),
so a result can be shared by every session of a process that asks for the same text,
source name, named values, level and limits. The cache is small and bounded: a window's
editor, compiling each keystroke's text, only ever hits it for a text it has seen.
"""

from __future__ import annotations

import functools
from collections.abc import Callable, Collection
from typing import Any, TypeVar

R = TypeVar("R")

CACHED_TEXTS = 128
"""Compiled results kept per language (least recently used dropped first)."""


def cached_compile(default_source: str) -> Callable[[Callable[..., R]], Callable[..., R]]:
    """Wrap `compile_fn(text, source=default_source, *, available=None, **options)` so
    that its results are kept for equal arguments (`available`, any collection, is
    compared as a set)."""
    return functools.partial(_wrap, default_source=default_source)


def _wrap(compile_fn: Callable[..., R], default_source: str) -> Callable[..., R]:
    @functools.lru_cache(maxsize=CACHED_TEXTS)
    def cached(text: str, source: str, available: frozenset[str] | None,
               options: tuple[tuple[str, Any], ...]) -> R:
        return compile_fn(text, source, available=available, **dict(options))

    @functools.wraps(compile_fn)
    def compile_once(text: str, source: str = default_source, *,
                     available: Collection[str] | None = None, **options: Any) -> R:
        key = (text, source, None if available is None else frozenset(available),
               tuple(sorted(options.items())))
        try:
            hash(key)
        except TypeError:  # an argument that cannot be a key: compile without the cache
            return compile_fn(text, source, available=available, **options)
        return cached(*key)

    compile_once.cache_clear = cached.cache_clear  # type: ignore[attr-defined]
    compile_once.cache_info = cached.cache_info  # type: ignore[attr-defined]
    return compile_once
