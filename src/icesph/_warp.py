"""Warp initialisation in one place: quiet start, device resolution with a clear error.

Warp's native library prints "Warp CUDA warning: Could not find or load the NVIDIA CUDA driver..." to the
process's stderr (a C ``fprintf``, which no Warp setting silences) whenever it starts on a machine without
a GPU driver. A user who never asked for a GPU reads that as something broken, so :func:`init` catches
what the native start writes and passes on all but that line; the line is kept and said again, as the
reason, only when a CUDA device is asked for and there is none (:func:`resolve_device`).
"""

import os
import sys
import tempfile

import warp as wp

__all__ = ["init", "resolve_device"]

_initialised = False
_NO_DRIVER = "Could not find or load the NVIDIA CUDA driver"
_cuda_notes: list[str] = []  # the lines about CUDA that init held back


def _start_quietly() -> None:
    """``wp.init()`` with its native stderr caught at the file descriptor and replayed, less the line about
    a missing CUDA driver."""
    try:
        fd = sys.stderr.fileno()
    except (AttributeError, OSError, ValueError):  # stderr is no real file (an embedding): nothing to filter
        wp.init()
        return
    sys.stderr.flush()
    saved = os.dup(fd)
    with tempfile.TemporaryFile() as caught:
        try:
            os.dup2(caught.fileno(), fd)
            wp.init()
        finally:
            sys.stderr.flush()
            os.dup2(saved, fd)
            os.close(saved)
            caught.seek(0)
            text = caught.read().decode(errors="replace")
    for line in text.splitlines(keepends=True):
        if _NO_DRIVER in line:
            _cuda_notes.append(line.strip())
        else:
            sys.stderr.write(line)
    sys.stderr.flush()


def init() -> None:
    global _initialised
    if not _initialised:
        wp.config.log_level = wp.LOG_WARNING
        _start_quietly()
        _initialised = True


def resolve_device(name: str) -> str:
    """Return a Warp device name, or raise ``ValueError`` saying which devices exist."""
    init()
    available = [d.alias for d in wp.get_devices()]
    if name == "cuda" and wp.get_cuda_device_count() > 0:
        return "cuda:0"
    if name in available:
        return name
    why = " (Warp could not find or load the NVIDIA CUDA driver)" if _cuda_notes and name.startswith("cuda") else ""
    raise ValueError(f"device {name!r} is not available here{why}; available devices: {', '.join(available)}")
