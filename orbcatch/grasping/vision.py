"""What the camera tells the learners: features of the object's pixels (lecture 000, "State Encoding").

* :func:`moments` -- the object's *optical centre of gravity* (the mask's centroid) and its principal
  axis from the second central moments, ``phi = 1/2 atan2(2 mu_11, mu_20 - mu_02)``.
* :func:`gripper_line_features` -- the slides' encoding for a parallel gripper: along the *gripper line*
  (the line the two fingers close on) the object's boundary is met at two points; ``L`` is their
  distance, ``theta_1 .. theta_4`` the angles between the gripper line and the object's contour on either
  side of each point (90 degrees: the contour is square to the closing direction, no slip), and ``D`` the
  distance between the gripper line's centre and the optical centre of gravity.
"""

from __future__ import annotations

import numpy as np

from orbcatch.grasping.render import Camera


def moments(mask: np.ndarray, cam: Camera) -> tuple[np.ndarray, float, float]:
    """(centroid in world cm, principal-axis angle phi in world radians, elongation) of a mask."""
    rows, cols = np.nonzero(mask)
    if len(rows) == 0:
        return np.array([np.nan, np.nan]), 0.0, 0.0
    u, v = cols + 0.5, rows + 0.5
    centroid = cam.world(u.mean(), v.mean())
    x, y = u - u.mean(), -(v - v.mean())  # world axes (image rows grow downwards)
    mu20, mu02, mu11 = (x * x).mean(), (y * y).mean(), (x * y).mean()
    phi = 0.5 * np.arctan2(2 * mu11, mu20 - mu02)
    spread = np.sqrt((mu20 - mu02) ** 2 + 4 * mu11**2)
    elongation = spread / (mu20 + mu02) if mu20 + mu02 > 0 else 0.0
    return centroid, float(phi), float(elongation)


def _boundary_hits(mask: np.ndarray, cam: Camera, centre: np.ndarray, direction: np.ndarray,
                   reach: float) -> list[np.ndarray]:
    """The first object pixel met walking in from each end of the gripper line (world points)."""
    ts = np.linspace(-reach, reach, int(4 * reach * cam.scale) + 1)
    pts = centre[None] + ts[:, None] * direction[None]
    cols = np.clip((pts[:, 0] - cam.centre[0]) * cam.scale + cam.size / 2, 0, cam.size - 1).astype(int)
    rows = np.clip(cam.size / 2 - (pts[:, 1] - cam.centre[1]) * cam.scale, 0, cam.size - 1).astype(int)
    inside = mask[rows, cols]
    if not inside.any():
        return []
    first, last = int(np.argmax(inside)), len(inside) - 1 - int(np.argmax(inside[::-1]))
    return [pts[first], pts[last]]


def _contour_angles(mask: np.ndarray, cam: Camera, hit: np.ndarray, direction: np.ndarray,
                    radius: float) -> tuple[float, float]:
    """Angles (degrees, 0..90) between the gripper line and the contour on its two sides near ``hit``."""
    rows, cols = np.nonzero(mask & ~_eroded(mask))
    if len(rows) == 0:
        return 0.0, 0.0
    pts = np.column_stack([(cols + 0.5 - cam.size / 2) / cam.scale + cam.centre[0],
                           (cam.size / 2 - rows - 0.5) / cam.scale + cam.centre[1]])
    near = pts[np.hypot(*(pts - hit).T) < radius]
    normal = np.array([-direction[1], direction[0]])
    angles = []
    for side in (1, -1):
        part = near[(near - hit) @ normal * side > 0]
        if len(part) == 0:
            angles.append(0.0)
            continue
        v = part.mean(axis=0) - hit
        cos = abs(v @ direction) / (np.linalg.norm(v) + 1e-12)
        angles.append(float(np.degrees(np.arccos(np.clip(cos, 0.0, 1.0)))))
    return angles[0], angles[1]


def _eroded(mask: np.ndarray) -> np.ndarray:
    m = mask.copy()
    m[1:] &= mask[:-1]
    m[:-1] &= mask[1:]
    m[:, 1:] &= mask[:, :-1]
    m[:, :-1] &= mask[:, 1:]
    return m


def gripper_line_features(mask: np.ndarray, cam: Camera, centre: np.ndarray, theta: float,
                          reach: float = 12.0) -> dict[str, float]:
    """``D``, ``L`` (cm) and ``theta_1..4`` (degrees) for a gripper line through ``centre`` at angle ``theta``."""
    direction = np.array([np.cos(theta), np.sin(theta)])
    optical, _, _ = moments(mask, cam)
    D = float(np.hypot(*(optical - centre))) if np.all(np.isfinite(optical)) else np.inf
    hits = _boundary_hits(mask, cam, np.asarray(centre, float), direction, reach)
    if not hits:
        return {"D": D, "L": 0.0, "theta_1": 0.0, "theta_2": 0.0, "theta_3": 0.0, "theta_4": 0.0}
    t1, t2 = _contour_angles(mask, cam, hits[0], direction, 1.5)
    t3, t4 = _contour_angles(mask, cam, hits[1], direction, 1.5)
    return {"D": D, "L": float(np.hypot(*(hits[1] - hits[0]))), "theta_1": t1, "theta_2": t2, "theta_3": t3,
            "theta_4": t4}
