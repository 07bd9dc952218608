"""Checkpoints: everything a run needs to continue bit for bit, in one file written atomically.

``checkpoint.npz`` in the output folder holds the current :class:`~icesph.state.State`, the solver's arrays
that carry over between steps (the correction matrices and artificial stress of the last force evaluation,
the bodies' accumulated impulse), the neighbour list with the positions it was built at (so the resumed run
rebuilds it at the same steps), and the schedule: step, time of the last output sample. It is written to a
temporary name, fsynced and renamed, so a kill at any moment leaves the previous checkpoint whole.
"""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np

from .atomic import atomic_write_bytes

__all__ = ["CHECKPOINT", "write_checkpoint", "read_checkpoint"]

CHECKPOINT = "checkpoint.npz"


def write_checkpoint(out_dir: str | Path, arrays: dict[str, np.ndarray], meta: dict) -> Path:
    buf = io.BytesIO()
    payload = {f"a_{k}": v for k, v in arrays.items()}
    payload.update({f"m_{k}": np.asarray(v) for k, v in meta.items()})
    np.savez(buf, **payload)
    path = Path(out_dir) / CHECKPOINT
    atomic_write_bytes(path, buf.getvalue())
    return path


def read_checkpoint(path: str | Path) -> tuple[dict[str, np.ndarray], dict]:
    with np.load(path, allow_pickle=False) as f:
        arrays = {k[2:]: f[k] for k in f.files if k.startswith("a_")}
        meta = {k[2:]: f[k].item() if f[k].ndim == 0 else f[k] for k in f.files if k.startswith("m_")}
    return arrays, meta
