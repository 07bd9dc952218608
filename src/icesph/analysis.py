"""Post-processing helpers shared by the case checks: periods, error norms."""

from __future__ import annotations

import numpy as np

__all__ = ["zero_crossings", "oscillation_period", "relative_l2", "block_average"]


def zero_crossings(t: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Times where ``y`` changes sign, by linear interpolation between samples."""
    t, y = np.asarray(t, float), np.asarray(y, float)
    s = np.sign(y)
    idx = np.nonzero(s[:-1] * s[1:] < 0)[0]
    return t[idx] - y[idx] * (t[idx + 1] - t[idx]) / (y[idx + 1] - y[idx])


def oscillation_period(t: np.ndarray, y: np.ndarray, mean: float = 0.0) -> float:
    """Period of an oscillation about ``mean`` from its zero crossings: a least-squares line through the
    crossing times against their index, times two. NaN when fewer than two crossings."""
    z = zero_crossings(t, np.asarray(y, float) - mean)
    if len(z) < 2:
        return float("nan")
    k = np.arange(len(z))
    slope = np.polyfit(k, z, 1)[0]
    return 2.0 * float(slope)


def relative_l2(y: np.ndarray, y_ref: np.ndarray) -> float:
    """Er = sqrt(sum (y - y_ref)^2) / sqrt(sum y_ref^2), the paper's Er_p (Sec. 5.1)."""
    y, y_ref = np.asarray(y, float), np.asarray(y_ref, float)
    return float(np.sqrt(np.sum((y - y_ref) ** 2)) / np.sqrt(np.sum(y_ref**2)))


def block_average(t: np.ndarray, y: np.ndarray, start: float, end: float, blocks: int = 8) -> dict:
    """Mean of ``y`` over ``start <= t <= end`` with its standard error from block averages: the window is
    cut into ``blocks`` blocks of equal length, and the standard error is the standard deviation of the block
    means over sqrt(blocks), which holds while a block is longer than the series' correlation time (a
    signal whose blocks still differ systematically, a drift, shows as a large error). Returns mean, stderr,
    blocks (their means) and the number of samples; NaN when the window holds fewer than two samples a block."""
    t, y = np.asarray(t, float), np.asarray(y, float)
    sel = (t >= start) & (t <= end)
    out = {"mean": float("nan"), "stderr": float("nan"), "block_means": [], "samples": int(sel.sum())}
    if sel.sum() < 2 * blocks:
        return out
    edges = np.linspace(start, end, blocks + 1)
    means = [float(np.mean(y[sel & (t >= a) & ((t < b) if k < blocks - 1 else (t <= b))]))
             for k, (a, b) in enumerate(zip(edges[:-1], edges[1:]))]
    out.update(mean=float(np.mean(y[sel])), stderr=float(np.std(means, ddof=1) / np.sqrt(blocks)),
               block_means=means)
    return out
