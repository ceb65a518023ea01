"""Exact initial volume fractions: the area of a polygon inside each cell of a grid.

interFoam's setFields marks whole cells in or out of a shape; the adapter instead writes
alpha = |cell intersect polygon| / |cell| for every cell, so the initial mud volume is the
case's exact area (to round-off) at any resolution and the initial volume front is exact.
Each cell is clipped against the polygon by Sutherland-Hodgman (a convex polygon clips any
polygon, here the other way round: the convex polygon is clipped by the four half-planes
of the rectangular cell) and measured by the shoelace formula.
"""
import numpy as np

__all__ = ["polygon_area", "clip_to_box", "cell_fractions"]


def polygon_area(vertices) -> float:
    """Signed area (counter-clockwise positive) of a polygon [m^2], shoelace formula."""
    v = np.asarray(vertices, dtype=float)
    if len(v) < 3:
        return 0.0
    x, y = v[:, 0], v[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))


def _clip(points, axis, bound, keep_below):
    """The part of polygon ``points`` on one side of the line x[axis] = bound."""
    out = []
    n = len(points)
    for k in range(n):
        a, b = points[k], points[(k + 1) % n]
        inside_a = a[axis] <= bound if keep_below else a[axis] >= bound
        inside_b = b[axis] <= bound if keep_below else b[axis] >= bound
        if inside_a:
            out.append(a)
        if inside_a != inside_b:
            s = (bound - a[axis]) / (b[axis] - a[axis])
            out.append((a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1])))
    return out


def clip_to_box(vertices, x0, x1, y0, y1) -> list:
    """The polygon ``vertices`` (convex, any orientation) cut to the box [x0, x1] x [y0, y1]."""
    points = [tuple(map(float, p)) for p in vertices]
    for axis, bound, below in ((0, x0, False), (0, x1, True), (1, y0, False), (1, y1, True)):
        if not points:
            break
        points = _clip(points, axis, bound, below)
    return points


def cell_fractions(vertices, x_faces, y_faces) -> np.ndarray:
    """alpha[j, i]: the fraction of cell [x_faces[i], x_faces[i+1]] x [y_faces[j], y_faces[j+1]]
    inside the convex polygon ``vertices`` (only the cells under its bounding box are clipped)."""
    x_faces, y_faces = np.asarray(x_faces, float), np.asarray(y_faces, float)
    v = np.asarray(vertices, dtype=float)
    alpha = np.zeros((y_faces.size - 1, x_faces.size - 1))
    i_range = np.nonzero((x_faces[1:] > v[:, 0].min()) & (x_faces[:-1] < v[:, 0].max()))[0]
    j_range = np.nonzero((y_faces[1:] > v[:, 1].min()) & (y_faces[:-1] < v[:, 1].max()))[0]
    for j in j_range:
        for i in i_range:
            x0, x1, y0, y1 = x_faces[i], x_faces[i + 1], y_faces[j], y_faces[j + 1]
            area = abs(polygon_area(clip_to_box(v, x0, x1, y0, y1)))
            alpha[j, i] = min(1.0, area / ((x1 - x0) * (y1 - y0)))
    return alpha
