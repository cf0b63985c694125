"""Exact area of a disk inside an axis-aligned box, for tests that measure a
packing from another engine's dump independently of DieFill's own measure.

At u = x - cx the disk covers [cy - h, cy + h], h = sqrt(r^2 - u^2), and the box
[y0, y1]: the covered height is min(cy + h, y1) - max(cy - h, y0) where positive.
Between the abscissae where h equals |y0 - cy| or |y1 - cy| each bound is a
constant or cy +- h, whose integral is cy du +- G, G(u) = (u sqrt(r^2 - u^2) +
r^2 asin(u / r)) / 2.
"""
import math


def _h(r, u):
    return math.sqrt(max(r * r - u * u, 0.0))


def _chord(r, u0, u1):
    def g(u):
        u = max(-r, min(r, u))
        return 0.5 * (u * _h(r, u) + r * r * math.asin(u / r))
    return g(u1) - g(u0)


def disk_area_in_box(cx, cy, r, x0, y0, x1, y1):
    lo, hi = max(x0, cx - r) - cx, min(x1, cx + r) - cx
    if hi <= lo:
        return 0.0
    cuts = {lo, hi}
    for d in (abs(y0 - cy), abs(y1 - cy)):
        if d < r:
            w = _h(r, d)
            cuts.update(u for u in (-w, w) if lo < u < hi)
    cuts = sorted(cuts)
    area = 0.0
    for u0, u1 in zip(cuts, cuts[1:]):
        du, hm = u1 - u0, _h(r, 0.5 * (u0 + u1))
        if min(cy + hm, y1) <= max(cy - hm, y0):
            continue  # the disk's chord misses the box here
        chord = _chord(r, u0, u1)
        top = cy * du + chord if cy + hm < y1 else y1 * du
        bottom = cy * du - chord if cy - hm > y0 else y0 * du
        area += top - bottom
    return area


def solid_fraction(disks, box):
    """Solid area fraction of the box (x0, y0, x1, y1) covered by disks [(x, y, r)]."""
    x0, y0, x1, y1 = box
    return sum(disk_area_in_box(x, y, r, x0, y0, x1, y1) for x, y, r in disks) / ((x1 - x0) * (y1 - y0))
