"""Grasp quality from the contacts: Ferrari and Canny's epsilon (1992), in the plane.

The slides' reward (lecture 000, "Applied model (cont.)") scores a grasp ``g`` by its grasp wrench
space, ``GWS(g)``. In 2-D a contact ``i`` at ``p_i`` (relative to the object's centre of gravity)
with inward unit normal ``n_i`` and tangent ``t_i`` can push with any force inside its friction cone
``|f_t| <= mu f_n``; with unit normal force the cone's two edges are

    f_i^{+-} = n_i +- mu t_i

and each edge is a planar wrench ``w = (f_x, f_y, tau / r)`` with ``tau = p_x f_y - p_y f_x`` and ``r``
the object's size (so that torque and force have the same unit). The grasp wrench space is the
convex hull of all edge wrenches (Ferrari-Canny's L1 version: total normal force at most 1). The
grasp is force closure when the origin lies inside the hull; its quality ``epsilon`` is the radius of
the largest ball around the origin inside the hull, the distance from the origin to the nearest
facet, and 0 when the origin is outside (or on the boundary: the hull is flat).
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import ConvexHull, QhullError


def contact_wrenches(points: np.ndarray, normals: np.ndarray, mu: float, r: float) -> np.ndarray:
    """(2k, 3) edge wrenches ``(f_x, f_y, tau / r)`` of k contacts: points (k, 2), inward normals (k, 2)."""
    points, normals = np.asarray(points, float).reshape(-1, 2), np.asarray(normals, float).reshape(-1, 2)
    normals = normals / np.linalg.norm(normals, axis=1, keepdims=True)
    tangents = np.stack([-normals[:, 1], normals[:, 0]], axis=1)
    forces = np.concatenate([normals + mu * tangents, normals - mu * tangents])  # (2k, 2)
    arms = np.concatenate([points, points])
    torque = arms[:, 0] * forces[:, 1] - arms[:, 1] * forces[:, 0]
    return np.column_stack([forces, torque / r])


def ferrari_canny_epsilon(points: np.ndarray, normals: np.ndarray, mu: float, r: float) -> float:
    """epsilon = min over hull facets of the origin's distance to the facet; 0 outside the hull."""
    wrenches = contact_wrenches(points, normals, mu, r)
    if len(wrenches) < 4 or np.linalg.matrix_rank(wrenches - wrenches.mean(axis=0), tol=1e-9) < 3:
        return 0.0  # a flat hull has no interior: no ball fits
    try:
        hull = ConvexHull(wrenches)
    except QhullError:
        return 0.0
    # facet planes a.x + b <= 0 inside, |a| = 1: the origin's signed distance to a facet is -b
    distances = -hull.equations[:, -1]
    return float(max(0.0, distances.min()))


def force_closure(points: np.ndarray, normals: np.ndarray, mu: float, r: float) -> bool:
    """The grasp resists every wrench (with enough force): the origin is strictly inside the hull."""
    return ferrari_canny_epsilon(points, normals, mu, r) > 0.0
