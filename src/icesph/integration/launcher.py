"""Launch plans: the fixed list of kernel launches of one step, recorded once and replayed.

Replaying recorded launches (``wp.launch(..., record_cmd=True)``) skips Warp's per-call argument packing,
which matters on the CPU where a small case spends a large share of a step in launch overhead. On the CPU
a Warp kernel runs as one serial loop; a plan therefore splits the big per-particle launches into two
halves over disjoint index ranges and runs one half on a worker thread (``shared/notes``: 1.4 to 2.0 times
on a whole step). Every split kernel takes its first index as a leading ``tid_offset`` argument. On a CUDA
device the plan is not split; the solver captures it into a CUDA graph instead.

On the CPU, :meth:`LaunchPlan.compile` goes one step further and records the plan as two CPU graphs
(Warp's ``ScopedCapture`` on the CPU: the launches replay in a C++ loop, without Python): the main
thread's graph holds every serial launch and the second half of each split one, the worker's graph the
first halves. The two replay at the same time on two threads and meet at each split launch through a pair
of counters in shared memory (:data:`_SYNC_SOURCE`: an atomic release store on one side, a spin on an
atomic acquire load on the other). A hand-off through a Python thread pool costs 40 to 60 us on this
machine kind (the sleeping thread has to be woken), which on a small case is a fifth of the step; the spin
costs a few microseconds. A wait that lasts (a half-step out of balance, or a core that another process
wants) yields the core at each spin past :data:`YIELD_AFTER`, so that the thread it waits for can run. The worker spins only while a step is in flight and for about a millisecond
after, then sleeps on an event.
"""

from __future__ import annotations

import ctypes
import os
import threading
import warnings
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor

import warp as wp

__all__ = ["LaunchPlan", "cpu_threads", "cpu_graphs_enabled"]

_POOL: ThreadPoolExecutor | None = None


def cpu_threads() -> int:
    """Threads for CPU launches: ICESPH_THREADS, else min(2, the cores this process may run on: a batch
    scheduler's allocation or ``taskset`` counts, not the machine's). 1 disables splitting.

    The two threads meet by spinning (module docstring), so they must have a core each: runs side by side
    on a machine with fewer than two free cores per run should set ICESPH_THREADS=1."""
    env = os.environ.get("ICESPH_THREADS")
    if env:
        return max(1, int(env))
    try:
        cores = len(os.sched_getaffinity(0))
    except (AttributeError, OSError):  # not on Linux
        cores = os.cpu_count() or 1
    return max(1, min(2, cores))


def cpu_graphs_enabled() -> bool:
    """Whether CPU plans are replayed as CPU graphs (ICESPH_CPU_GRAPHS=0 turns it off)."""
    return os.environ.get("ICESPH_CPU_GRAPHS", "1") != "0"


def _pool() -> ThreadPoolExecutor:
    global _POOL
    if _POOL is None:
        _POOL = ThreadPoolExecutor(max_workers=1, thread_name_prefix="icesph-launch")
    return _POOL


# -- the two threads' meeting points --------------------------------------------------------------------
# Counters (int64) in one host array: GO, DONE: posted by the main and the worker thread; SEEN_GO,
# SEEN_DONE: how many of them the worker and the main thread have consumed; FAILED: set when a wait ran
# out of spins (the other side never came: a bug), so the step is reported instead of hanging forever;
# FOUND: result of the worker's peek.
GO, DONE, SEEN_GO, SEEN_DONE, FAILED, FOUND = range(6)

#: held by the main thread while a CPU graph is being recorded, and by the worker thread around each of its idle
#: peeks. Warp's CPU capture is one global per process on the Python side: a launch from the worker thread while
#: the main thread records registers the worker's array in the main thread's graph, racing the main thread's own
#: registrations, and that graph's replay then fails now and then with "unresolved DATA_PTR relocation" (seen in
#: CI, in the case-file fuzz test, which builds many models in one process).
_CAPTURE_LOCK = threading.Lock()

_SYNC_SOURCE = {
    # spin until counter[slot] passes what this side has consumed (counter[mine]), then consume one; after
    # yield_after spins, give the core up at each further one (yield_fn: the address of sched_yield, or 0)
    "wait": """
    long long* p = (long long*)counters.data;
    const long long target = p[mine] + 1;
    long long spins = 0;
    while (__atomic_load_n(p + slot, __ATOMIC_ACQUIRE) < target) {
        if (++spins > max_spins) { __atomic_store_n(p + 4, 1LL, __ATOMIC_RELEASE); break; }
        if (spins > yield_after && yield_fn != 0) {
            typedef void (*yield_t)();  // sched_yield returns an int, which no one reads
            yield_t give_up_core = reinterpret_cast<yield_t>(yield_fn);
            give_up_core();  // a long wait: let whatever else wants this core run
        } else {
#if defined(__x86_64__) || defined(__i386__)
            __builtin_ia32_pause();
#endif
        }
    }
    p[mine] = target;
""",
    # the worker's look-out between steps: like wait on GO, but consumes nothing
    "peek": """
    long long* p = (long long*)counters.data;
    long long spins = 0;
    long long found = 0;
    while (spins < max_spins) {
        if (__atomic_load_n(p + 0, __ATOMIC_ACQUIRE) > p[2]) { found = 1; break; }
#if defined(__x86_64__) || defined(__i386__)
        __builtin_ia32_pause();
#endif
        ++spins;
    }
    p[5] = found;
""",
    # this side's counter[slot] += 1, released: everything written before it is seen by the other side
    "post": """
    long long* p = (long long*)counters.data;
    __atomic_store_n(p + slot, p[slot] + 1, __ATOMIC_RELEASE);
""",
}

#: spins of a wait inside a step before it gives up (minutes to hours, far beyond any half-step on a CPU: only a
#: bug gets there; a worker that fails releases the waits at once instead)
_WAIT_SPINS = 1 << 34
#: spins of a wait (about 10 to 40 us of pause instructions) before each further one yields the core. A wait
#: that spins on a core another process also wants keeps the thread it waits for off that core: two runs of two
#: threads each on two cores went 15 times slower, not two; yielding hands the core over. An uncontended wait
#: this long is a half-step out of balance, where a yield returns at once (0: never yield)
YIELD_AFTER = 1 << 12


def _sched_yield_address() -> int:
    """The address of the C library's ``sched_yield`` (0 where there is none: the waits only spin)."""
    try:
        return ctypes.cast(ctypes.CDLL(None).sched_yield, ctypes.c_void_p).value or 0
    except (OSError, AttributeError, TypeError):
        return 0
#: spins of the worker's look-out between steps (about a millisecond) before it sleeps
_PEEK_SPINS = 1 << 15


class _CpuWorker:
    """The process's worker thread for CPU graphs, with its counters and sync kernels (built on first use)."""

    _instance: _CpuWorker | None = None
    _lock = threading.Lock()

    @classmethod
    def get(cls) -> _CpuWorker:
        with cls._lock:
            if cls._instance is None:
                cls._instance = cls()
            return cls._instance

    def __init__(self):
        @wp.func_native(_SYNC_SOURCE["wait"])
        def _wait(counters: wp.array(dtype=wp.int64), slot: int, mine: int, max_spins: wp.int64,
                  yield_after: wp.int64, yield_fn: wp.int64): ...

        @wp.func_native(_SYNC_SOURCE["peek"])
        def _peek(counters: wp.array(dtype=wp.int64), max_spins: wp.int64): ...

        @wp.func_native(_SYNC_SOURCE["post"])
        def _post(counters: wp.array(dtype=wp.int64), slot: int): ...

        @wp.kernel(module="unique", enable_backward=False)
        def wait_kernel(counters: wp.array(dtype=wp.int64), slot: int, mine: int, max_spins: wp.int64,
                        yield_after: wp.int64, yield_fn: wp.int64):
            _wait(counters, slot, mine, max_spins, yield_after, yield_fn)

        @wp.kernel(module="unique", enable_backward=False)
        def peek_kernel(counters: wp.array(dtype=wp.int64), max_spins: wp.int64):
            _peek(counters, max_spins)

        @wp.kernel(module="unique", enable_backward=False)
        def post_kernel(counters: wp.array(dtype=wp.int64), slot: int):
            _post(counters, slot)

        self.counters = wp.zeros(8, dtype=wp.int64, device="cpu")
        c = self.counters

        def rec(kernel, inputs):
            return wp.launch(kernel, 1, inputs=[c] + inputs, device="cpu", record_cmd=True)

        self.post_go = rec(post_kernel, [GO])
        self.post_done = rec(post_kernel, [DONE])
        yielding = [wp.int64(YIELD_AFTER if YIELD_AFTER > 0 else _WAIT_SPINS), wp.int64(_sched_yield_address())]
        self.wait_go = rec(wait_kernel, [GO, SEEN_GO, wp.int64(_WAIT_SPINS)] + yielding)
        self.wait_done = rec(wait_kernel, [DONE, SEEN_DONE, wp.int64(_WAIT_SPINS)] + yielding)
        self._peek = rec(peek_kernel, [wp.int64(_PEEK_SPINS)])
        # the sync kernels compile here, not inside a capture
        self._peek.launch()
        values = ctypes.c_int64 * 8
        self._view = values.from_address(c.ptr)
        self._job = None
        self._error: Exception | None = None
        self._wake = threading.Event()
        self._run_lock = threading.Lock()
        self._thread = threading.Thread(target=self._loop, name="icesph-cpu-graph", daemon=True)
        self._thread.start()

    def _loop(self) -> None:
        while True:
            with _CAPTURE_LOCK:
                self._peek.launch()
            if self._view[FOUND]:
                try:
                    wp.capture_launch(self._job)
                except Exception as e:  # release the main thread's waits at once, and say why at its end
                    self._error = e
                    self._view[FAILED] = 1
                    self._view[DONE] = 1 << 62
                    return
            else:
                self._wake.wait(0.05)
                self._wake.clear()

    def run(self, main_graph, worker_graph) -> None:
        with self._run_lock:
            if self._view[FAILED]:
                raise RuntimeError(f"icesph: the CPU worker thread failed earlier ({self._error}); rerun with "
                                   "ICESPH_CPU_GRAPHS=0")
            self._job = worker_graph
            self._wake.set()
            wp.capture_launch(main_graph)
            if self._view[FAILED]:
                why = self._error or "a wait ran out of spins"
                raise RuntimeError(f"icesph: the CPU worker thread did not meet the main thread within a step ({why}); "
                                   "rerun with ICESPH_CPU_GRAPHS=0 and report it")


class LaunchPlan:
    """An ordered list of recorded launches and plain calls."""

    #: below this many threads a launch is not split (the hand-off would cost more than it saves)
    SPLIT_MIN = 384

    def __init__(self, device):
        self.device = device
        self._items: list = []
        self._split = not wp.get_device(device).is_cuda and cpu_threads() > 1
        self._graphs = None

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

    def add_call(self, fn: Callable[[], None], cpu_graph: bool = True) -> None:
        """Add a plain call. With ``cpu_graph``, it must consist of Warp operations that a CPU capture records
        (launches, ...), since :meth:`compile` records it; without, the CPU graphs end before it and begin
        again after it, and it runs from Python at every replay (a CUDA graph records it either way)."""
        self._items.append(_Call(fn, cpu_graph))

    def compile(self) -> bool:
        """On the CPU, record the plan as CPU graphs: for each stretch between calls kept out of them, the main
        and the worker thread's where launches are split (see the module docstring), else one; returns
        whether it did. Later :meth:`run` calls replay them."""
        if self._graphs is not None:
            return True
        if wp.get_device(self.device).is_cuda or not cpu_graphs_enabled():
            return False
        stretches, current = [], []
        for item in self._items:
            if isinstance(item, _Call) and not item.cpu_graph:
                stretches += [current, item] if current else [item]
                current = []
            else:
                current.append(item)
        if current:
            stretches.append(current)
        try:
            with _CAPTURE_LOCK:
                graphs = self._record(stretches)
        except Exception as e:  # a Warp without CPU graphs (before 1.19) or without the sync kernels' builtins
            warnings.warn(f"icesph: CPU graphs unavailable ({e}); launching through a thread pool", stacklevel=2)
            return False
        self._graphs = graphs
        return True

    def _record(self, stretches: list) -> list:
        graphs = []
        for stretch in stretches:
            if isinstance(stretch, _Call):
                graphs.append(stretch)
            elif any(isinstance(i, tuple) for i in stretch):
                worker = _CpuWorker.get()
                graphs.append((*self._capture(worker, stretch), worker))  # they hold this worker's counters
            else:  # nothing split (one thread, or a small model): one graph, still without Python per launch
                with wp.ScopedCapture(device=self.device) as serial:
                    self._run_items(stretch)
                graphs.append((serial.graph, None, None))
        return graphs

    def _capture(self, worker: _CpuWorker, items: list):
        with wp.ScopedCapture(device=self.device) as main:
            for item in items:
                if isinstance(item, tuple):
                    worker.post_go.launch()
                    item[1].launch()
                    worker.wait_done.launch()
                else:
                    _run_serial(item)
        with wp.ScopedCapture(device=self.device) as side:
            for item in items:
                if isinstance(item, tuple):
                    worker.wait_go.launch()
                    item[0].launch()
                    worker.post_done.launch()
        return main.graph, side.graph

    def run(self) -> None:
        if self._graphs is not None:
            for entry in self._graphs:
                if isinstance(entry, _Call):
                    entry.fn()
                    continue
                main, side, worker = entry
                if side is None:
                    wp.capture_launch(main)
                else:
                    worker.run(main, side)
            return
        self._run_items(self._items)

    def _run_items(self, items: list | None = None) -> None:
        for item in self._items if items is None else items:
            if isinstance(item, tuple):
                future = _pool().submit(item[0].launch)
                item[1].launch()
                future.result()
            else:
                _run_serial(item)



class _Call:
    """A plain call of a plan, and whether CPU graphs may record it."""

    __slots__ = ("fn", "cpu_graph")

    def __init__(self, fn: Callable[[], None], cpu_graph: bool):
        self.fn, self.cpu_graph = fn, cpu_graph


def _run_serial(item) -> None:
    """Run one unsplit plan item: a recorded launch or a plain call."""
    if isinstance(item, wp.Launch):
        item.launch()
    else:
        item.fn()
