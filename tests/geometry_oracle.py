"""An independent, vectorised oracle of the collision model, for property tests.

Segment-to-square distance: zero if the segment meets the square (Liang-Barsky), otherwise the
minimum of the endpoint-to-square and corner-to-segment distances.
"""

from __future__ import annotations

import numpy as np

EPS = 1e-9


def _floor(clearance: float) -> float:
    """The least distance that keeps ``clearance``: a relative tolerance, so a positive
    clearance however small never accepts distance 0 (touching or inside an obstacle)."""
    return -EPS if clearance == 0 else clearance - EPS * min(clearance, 1.0)


def _point_square(px, py, cx, cy):
    dx = np.maximum(np.abs(px - cx) - 0.5, 0.0)
    dy = np.maximum(np.abs(py - cy) - 0.5, 0.0)
    return np.hypot(dx, dy)


def _point_segment(px, py, a, b):
    d = b - a
    l2 = float(d @ d)
    if l2 == 0.0:
        return np.hypot(px - a[0], py - a[1])
    t = np.clip(((px - a[0]) * d[0] + (py - a[1]) * d[1]) / l2, 0.0, 1.0)
    return np.hypot(px - (a[0] + t * d[0]), py - (a[1] + t * d[1]))


def _clip(a, b, cx, cy):
    """Parameter interval [t0, t1] of the segment inside each square (t0 > t1: no contact)."""
    t0 = np.zeros_like(cx)
    t1 = np.ones_like(cx)
    for axis, c in ((0, cx), (1, cy)):
        d = b[axis] - a[axis]
        lo, hi = c - 0.5 - a[axis], c + 0.5 - a[axis]
        if d == 0.0:
            outside = (lo > 0) | (hi < 0)
            t0 = np.where(outside, 2.0, t0)
            continue
        e, l = np.minimum(lo / d, hi / d), np.maximum(lo / d, hi / d)
        t0, t1 = np.maximum(t0, e), np.minimum(t1, l)
    return t0, t1


def segment_free(blocked: np.ndarray, clearance: float, a, b) -> bool:
    """Brute force over all blocked cells and the map border."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    h, w = blocked.shape
    for p in (a, b):
        margin = min(p[0] + 0.5, w - 0.5 - p[0], p[1] + 0.5, h - 0.5 - p[1])
        if margin < _floor(clearance) or (clearance > 0 and margin <= 0):
            return False
    ys, xs = np.nonzero(blocked)
    cx, cy = xs.astype(float), ys.astype(float)
    if cx.size == 0:
        return True
    t0, t1 = _clip(a, b, cx, cy)
    touching = t0 <= t1
    if clearance > 0:
        dist = np.minimum(_point_square(a[0], a[1], cx, cy), _point_square(b[0], b[1], cx, cy))
        for sx in (-0.5, 0.5):
            for sy in (-0.5, 0.5):
                dist = np.minimum(dist, _point_segment(cx + sx, cy + sy, a, b))
        dist = np.where(touching, 0.0, dist)
        return bool(np.all((dist >= _floor(clearance)) & (dist > 0)))
    tm = 0.5 * (t0 + t1)
    mx, my = a[0] + tm * (b[0] - a[0]), a[1] + tm * (b[1] - a[1])
    inside = touching & (np.abs(mx - cx) < 0.5 - EPS) & (np.abs(my - cy) < 0.5 - EPS)
    if inside.any():
        return False
    return not _crosses_pinch(blocked, a, b) and not _along_inner_edge(blocked, a, b)


def _along_inner_edge(blocked, a, b) -> bool:
    """An axis-parallel piece on an edge between two blocked cells (outside = blocked)."""
    h, w = blocked.shape
    padded = np.ones((h + 2, w + 2), bool)
    padded[1:-1, 1:-1] = blocked
    if abs(a[0] - b[0]) < EPS:  # vertical: the edge x = k + 0.5 between columns k and k + 1
        k = a[0] - 0.5
        if abs(k - round(k)) > EPS:
            return False
        k = int(round(k))
        lo, hi = min(a[1], b[1]), max(a[1], b[1])
        for y in range(int(np.floor(lo + 0.5)) - 1, int(np.ceil(hi + 0.5)) + 1):
            both = padded[y + 1, k + 1] and padded[y + 1, k + 2] if -1 <= y < h and -1 <= k < w else False
            if both and min(hi, y + 0.5) - max(lo, y - 0.5) > EPS:
                return True
        return False
    if abs(a[1] - b[1]) < EPS:
        return _along_inner_edge(blocked.T, (a[1], a[0]), (b[1], b[0]))
    return False


def _crosses_pinch(blocked, a, b) -> bool:
    h, w = blocked.shape
    padded = np.ones((h + 2, w + 2), bool)
    padded[1:-1, 1:-1] = blocked
    # corner between cells (x, y), (x+1, y), (x, y+1), (x+1, y+1), for x, y in -1..w-1
    tl, tr, bl, br = padded[:-1, :-1], padded[:-1, 1:], padded[1:, :-1], padded[1:, 1:]
    pinch = (tl & br & ~tr & ~bl) | (tr & bl & ~tl & ~br)
    ys, xs = np.nonzero(pinch)
    if xs.size == 0:
        return False
    px, py = xs - 1 + 0.5, ys - 1 + 0.5
    return bool(np.any(_point_segment(px, py, a, b) < EPS))
