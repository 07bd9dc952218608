"""Launch plans: the fixed list of kernel launches of one step, recorded once and replayed.

Replaying recorded launches (``wp.launch(..., record_cmd=True)``) skips Warp's per-call argument packing,
which matters on the CPU where a small case spends a large share of a step in launch overhead. On the CPU
a Warp kernel runs as one serial loop; a plan therefore splits the big per-particle launches into two
halves over disjoint index ranges and runs one half on a worker thread: the launch releases the GIL, so the
halves run on two cores at once (``shared/notes``: 1.4 to 2.0 times on a whole step). Every split kernel
takes its first index as a leading ``tid_offset`` argument. On a CUDA device the plan is not split; the
solver captures it into a CUDA graph instead.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor

import warp as wp

__all__ = ["LaunchPlan", "cpu_threads"]

_POOL: ThreadPoolExecutor | None = None


def cpu_threads() -> int:
    """Worker threads for CPU launches: ICESPH_THREADS, else min(2, cores). 1 disables splitting."""
    env = os.environ.get("ICESPH_THREADS")
    if env:
        return max(1, int(env))
    return max(1, min(2, os.cpu_count() or 1))


def _pool() -> ThreadPoolExecutor:
    global _POOL
    if _POOL is None:
        _POOL = ThreadPoolExecutor(max_workers=1, thread_name_prefix="icesph-launch")
    return _POOL


class LaunchPlan:
    """An ordered list of recorded launches and plain calls."""

    #: below this many threads a launch is not split (the hand-off would cost more than it saves)
    SPLIT_MIN = 384

    def __init__(self, device):
        self.device = device
        self._items: list = []
        self._split = not wp.get_device(device).is_cuda and cpu_threads() > 1

    def add(self, kernel, dim: int, inputs: list, outputs: list, *, offset: int | None = None) -> None:
        """Add a launch of ``dim`` threads. With ``offset`` given, the kernel's first argument is the index
        offset (``tid_offset``) and the launch may be split in two."""
        if dim <= 0:
            return
        if offset is None:
            self._items.append(wp.launch(kernel, dim, inputs=inputs, outputs=outputs, device=self.device, record_cmd=True))
            return
        if self._split and dim >= self.SPLIT_MIN:
            half = dim // 2
            a = wp.launch(kernel, half, inputs=[offset] + inputs, outputs=outputs, device=self.device, record_cmd=True)
            b = wp.launch(kernel, dim - half, inputs=[offset + half] + inputs, outputs=outputs, device=self.device,
                          record_cmd=True)
            self._items.append((a, b))
        else:
            self._items.append(wp.launch(kernel, dim, inputs=[offset] + inputs, outputs=outputs, device=self.device,
                                         record_cmd=True))

    def add_call(self, fn: Callable[[], None]) -> None:
        self._items.append(fn)

    def run(self) -> None:
        for item in self._items:
            if isinstance(item, tuple):
                future = _pool().submit(item[0].launch)
                item[1].launch()
                future.result()
            elif callable(item) and not isinstance(item, wp.Launch):
                item()
            else:
                item.launch()
