"""Device memory of a run: every Warp array that its objects hold, found by walking their attributes.

:func:`device_arrays` walks a model, its states and its solver (the neighbour list included) through their
attributes, dataclass fields, lists, tuples and dicts, and lists each distinct allocation once (arrays that
share memory are counted once), with the path it was first found by. ``benchmarks/memory.py`` reports the
sum per particle.
"""

from __future__ import annotations

import os

import warp as wp

__all__ = ["device_arrays", "device_bytes", "free_bytes", "reachable_arrays"]


def free_bytes(device) -> int | None:
    """The memory a run may still allocate on ``device`` [bytes]: a GPU's free memory, or on the CPU the
    kernel's estimate of the memory available without swapping (``MemAvailable``); None where unknown."""
    dev = wp.get_device(device)
    if dev.is_cuda:
        return int(dev.free_memory)
    try:
        with open("/proc/meminfo") as f:
            for line in f:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except OSError:
        pass
    try:
        return os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (ValueError, OSError, AttributeError):
        return None


def device_arrays(roots: dict, max_depth: int = 4) -> dict[str, int]:
    """{path: bytes} of the distinct Warp arrays reachable from ``roots`` ({name: object})."""
    return {path: int(a.capacity if a.capacity else a.size * wp.types.type_size_in_bytes(a.dtype))
            for path, a in reachable_arrays(roots, max_depth).items()}


def reachable_arrays(roots: dict, max_depth: int = 4) -> dict[str, wp.array]:
    """{path: array} of the distinct Warp arrays (one per allocation) reachable from ``roots`` ({name: object})
    through attributes, dataclass fields, lists, tuples and dicts."""
    seen_obj: set[int] = set()
    seen_ptr: set[int] = set()
    out: dict[str, wp.array] = {}

    def visit(obj, path: str, depth: int):
        if isinstance(obj, wp.array):
            key = obj.ptr
            if key is not None and key not in seen_ptr:
                seen_ptr.add(key)
                out[path] = obj
            return
        if depth > max_depth or id(obj) in seen_obj or isinstance(obj, (str, bytes, int, float, type)):
            return
        seen_obj.add(id(obj))
        if isinstance(obj, dict):
            items = obj.items()
        elif isinstance(obj, (list, tuple)):
            items = enumerate(obj)
        elif hasattr(obj, "__dict__"):
            items = vars(obj).items()
        else:
            return
        for k, v in items:
            visit(v, f"{path}.{k}", depth + 1)

    for name, obj in roots.items():
        visit(obj, name, 0)
    return out


def device_bytes(roots: dict) -> int:
    """Total bytes of :func:`device_arrays`."""
    return sum(device_arrays(roots).values())
