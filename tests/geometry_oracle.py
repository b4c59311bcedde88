"""An independent, vectorised oracle of the collision model, for property tests.

Segment-to-square distance: zero if the segment meets the square (Liang-Barsky), otherwise the
minimum of the endpoint-to-square and corner-to-segment distances.
"""

from __future__ import annotations

import numpy as np

EPS = 1e-9


def _floor(clearance: float) -> float:
    """The least distance that keeps ``clearance``: the tolerance is at most a thousandth of
    it, so a positive clearance however small never accepts distance 0 (touching or inside an
    obstacle)."""
    return -EPS if clearance == 0 else clearance - min(EPS, clearance / 1000.0)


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
        enter, leave = np.minimum(lo / d, hi / d), np.maximum(lo / d, hi / d)
        t0, t1 = np.maximum(t0, enter), np.minimum(t1, leave)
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
        k = round(k)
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


# ---------------------------------------------------------------------------------------------
# Many pieces at once: the same collision model, vectorised over (piece, blocked square) pairs,
# for checking whole plans at volume. Shares nothing with the planners or the project's checker.
# ---------------------------------------------------------------------------------------------

#: Pairs evaluated per numpy block; bounds the memory of one block to a few megabytes.
_BLOCK = 1 << 18


def keeps_clearance(distance, clearance: float):
    """Whether ``distance`` keeps ``clearance`` (the README's rule with its rounding slack).

    A positive clearance is never kept at distance 0 (the slack is at most a thousandth of it, and at most ``EPS``),
    so no tiny clearance lets a piece touch an obstacle; at clearance 0 the slack is ``EPS``.
    """
    distance = np.asarray(distance, float)
    if clearance > 0:
        return (distance > 0) & (distance >= clearance - min(EPS, clearance / 1000.0))
    return distance >= -EPS


def _as_points(p) -> np.ndarray:
    return np.asarray(p, float).reshape(-1, 2)


def _border_margin(p: np.ndarray, h: int, w: int) -> np.ndarray:
    """Distance from each point to the outside of the map (negative outside)."""
    return np.minimum.reduce([p[:, 0] + 0.5, w - 0.5 - p[:, 0], p[:, 1] + 0.5, h - 0.5 - p[:, 1]])


def _near_pairs(a, b, cx, cy, reach):
    """All (piece, square) index pairs whose axis gaps are at most ``reach``.

    A square whose centre is farther than ``reach`` = clearance + 0.5 from a piece's bounding
    box along x or y is farther than the clearance from the piece: leaving it out is exact.
    """
    lo, hi = np.minimum(a, b), np.maximum(a, b)
    step = max(1, _BLOCK // max(1, cx.size))
    out_p, out_q = [], []
    for s in range(0, len(a), step):
        low, up = lo[s:s + step], hi[s:s + step]
        near = ((cx[None, :] >= low[:, :1] - reach) & (cx[None, :] <= up[:, :1] + reach)
                & (cy[None, :] >= low[:, 1:] - reach) & (cy[None, :] <= up[:, 1:] + reach))
        p, q = np.nonzero(near)
        out_p.append(p + s)
        out_q.append(q)
    if not out_p:
        return np.zeros(0, int), np.zeros(0, int)
    return np.concatenate(out_p), np.concatenate(out_q)


def _clip_pairs(a, b, cx, cy):
    """Liang-Barsky per pair: parameter interval [t0, t1] of piece inside square (t0 > t1: none)."""
    t0 = np.zeros(len(cx))
    t1 = np.ones(len(cx))
    for axis, c in ((0, cx), (1, cy)):
        d = b[:, axis] - a[:, axis]
        lo, hi = c - 0.5 - a[:, axis], c + 0.5 - a[:, axis]
        flat = d == 0.0
        safe = np.where(flat, 1.0, d)
        enter, leave = np.minimum(lo / safe, hi / safe), np.maximum(lo / safe, hi / safe)
        t0 = np.where(flat, np.where((lo > 0) | (hi < 0), 2.0, t0), np.maximum(t0, enter))
        t1 = np.where(flat, t1, np.minimum(t1, leave))
    return t0, t1


def _points_to_pieces(px, py, a, b):
    """Distance from point i to piece i, elementwise."""
    d = b - a
    l2 = np.einsum("ij,ij->i", d, d)
    t = np.where(l2 > 0, ((px - a[:, 0]) * d[:, 0] + (py - a[:, 1]) * d[:, 1]) / np.where(l2 > 0, l2, 1.0), 0.0)
    t = np.clip(t, 0.0, 1.0)
    return np.hypot(px - (a[:, 0] + t * d[:, 0]), py - (a[:, 1] + t * d[:, 1]))


def _pair_distance(a, b, cx, cy):
    """Exact distance from piece i to square i: 0 if they meet, else the least of the endpoint
    to square and square corner to piece distances (convex polygon against a segment)."""
    t0, t1 = _clip_pairs(a, b, cx, cy)
    dist = np.minimum(_point_square(a[:, 0], a[:, 1], cx, cy), _point_square(b[:, 0], b[:, 1], cx, cy))
    for sx in (-0.5, 0.5):
        for sy in (-0.5, 0.5):
            dist = np.minimum(dist, _points_to_pieces(cx + sx, cy + sy, a, b))
    return np.where(t0 <= t1, 0.0, dist)


def _padded(blocked: np.ndarray) -> np.ndarray:
    h, w = blocked.shape
    padded = np.ones((h + 2, w + 2), bool)
    padded[1:-1, 1:-1] = blocked
    return padded


def pinch_corners(blocked: np.ndarray) -> np.ndarray:
    """``(k, 2)`` pinch points: corners shared by exactly two diagonal blocked cells (outside
    the map counts as blocked)."""
    padded = _padded(blocked)
    tl, tr, bl, br = padded[:-1, :-1], padded[:-1, 1:], padded[1:, :-1], padded[1:, 1:]
    ys, xs = np.nonzero((tl & br & ~tr & ~bl) | (tr & bl & ~tl & ~br))
    return np.column_stack([xs - 0.5, ys - 0.5]).astype(float)


def inner_edges(blocked: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Unit edges shared by two blocked squares (outside = blocked): vertical ones as rows
    ``(x, y_centre)`` of the line x with the edge spanning y_centre +- 0.5, horizontal ones as
    ``(y, x_centre)``."""
    padded = _padded(blocked)
    ys, ks = np.nonzero(padded[:, :-1] & padded[:, 1:])  # columns ks - 1 and ks share x = ks - 0.5
    vertical = np.column_stack([ks - 0.5, ys - 1.0]).astype(float)
    ks, xs = np.nonzero(padded[:-1, :] & padded[1:, :])
    horizontal = np.column_stack([ks - 0.5, xs - 1.0]).astype(float)
    return vertical, horizontal


def _runs_along(line, lo, hi, edges):
    """Per piece on the line ``line`` over [lo, hi]: does it overlap an edge by more than EPS?"""
    hit = np.zeros(len(line), bool)
    if len(line) == 0 or len(edges) == 0:
        return hit
    on = np.abs(line[:, None] - edges[None, :, 0]) < EPS
    overlap = np.minimum(hi[:, None], edges[None, :, 1] + 0.5) - np.maximum(lo[:, None], edges[None, :, 1] - 0.5)
    return np.any(on & (overlap > EPS), axis=1)


def pieces_free(blocked: np.ndarray, clearance: float, a, b) -> np.ndarray:
    """Per piece ``a[i]``-``b[i]``: whether it is free at ``clearance``, by brute force over
    every blocked square and the map border (same model as :func:`segment_free`, with the
    README's relative rounding slack for small clearances)."""
    blocked = np.asarray(blocked, bool)
    a, b = _as_points(a), _as_points(b)
    h, w = blocked.shape
    free = keeps_clearance(np.minimum(_border_margin(a, h, w), _border_margin(b, h, w)), clearance)
    free &= np.all(np.isfinite(a), axis=1) & np.all(np.isfinite(b), axis=1)
    ys, xs = np.nonzero(blocked)
    cx, cy = xs.astype(float), ys.astype(float)
    if clearance > 0:
        p, q = _near_pairs(a, b, cx, cy, clearance + 0.5)
        bad = ~keeps_clearance(_pair_distance(a[p], b[p], cx[q], cy[q]), clearance)
        free[p[bad]] = False
        return free
    p, q = _near_pairs(a, b, cx, cy, 0.5)
    ap, bp, qx, qy = a[p], b[p], cx[q], cy[q]
    t0, t1 = _clip_pairs(ap, bp, qx, qy)
    tm = 0.5 * (t0 + t1)
    mx, my = ap[:, 0] + tm * (bp[:, 0] - ap[:, 0]), ap[:, 1] + tm * (bp[:, 1] - ap[:, 1])
    inside = (t0 <= t1) & (np.abs(mx - qx) < 0.5 - EPS) & (np.abs(my - qy) < 0.5 - EPS)
    free[p[inside]] = False
    pinches = pinch_corners(blocked)
    if len(pinches):
        p, q = _near_pairs(a, b, pinches[:, 0], pinches[:, 1], EPS)
        hit = _points_to_pieces(pinches[q, 0], pinches[q, 1], a[p], b[p]) < EPS
        free[p[hit]] = False
    vertical, horizontal = inner_edges(blocked)
    v = np.abs(a[:, 0] - b[:, 0]) < EPS
    free[v] &= ~_runs_along(a[v, 0], np.minimum(a[v, 1], b[v, 1]), np.maximum(a[v, 1], b[v, 1]), vertical)
    hz = np.abs(a[:, 1] - b[:, 1]) < EPS
    free[hz] &= ~_runs_along(a[hz, 1], np.minimum(a[hz, 0], b[hz, 0]), np.maximum(a[hz, 0], b[hz, 0]), horizontal)
    return free


def polyline_free(blocked: np.ndarray, clearance: float, path) -> np.ndarray:
    """Per piece of a ``(k, 2)`` polyline (a single point is checked as a piece of length 0)."""
    path = _as_points(path)
    if len(path) == 1:
        return pieces_free(blocked, clearance, path, path)
    return pieces_free(blocked, clearance, path[:-1], path[1:])


def free_cells(blocked: np.ndarray, clearance: float) -> np.ndarray:
    """``(h, w)`` bool: cells whose centre is a free point at ``clearance``."""
    h, w = np.asarray(blocked).shape
    ys, xs = np.mgrid[0:h, 0:w]
    centres = np.column_stack([xs.ravel(), ys.ravel()]).astype(float)
    return pieces_free(blocked, clearance, centres, centres).reshape(h, w)
