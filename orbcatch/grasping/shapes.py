"""The objects on the table, seen from above (lecture 000: "to grasp virtually planar objects").

Each object is a list of convex parts in its own frame (centimetres): ``("poly", vertices)`` or
``("circle", (cx, cy), radius)``. pymunk needs convex shapes, so the non-convex ones (the L, the
mug's handle, the telephone) are unions of convex parts on one rigid body; pymunk puts the body's
centre of gravity where the parts' areas put it.

| name      | parts                                              | why it is here                          |
|-----------|----------------------------------------------------|-----------------------------------------|
| box       | one 8 x 6 rectangle                                | the hand-worked grasp of quality tests  |
| bar       | one 16 x 3 rectangle                               | long: only a few orientations hold      |
| L         | 10 x 3 and 3 x 8 rectangles                        | non-convex, centre of gravity off-body  |
| disc      | a circle of radius 4                               | every orientation alike                 |
| mug       | a circle of radius 4 and a 3-part handle loop      | the slides' "Reinforcement vs Brute Force: Mug" |
| telephone | a trapezoid base and a handset (bar, two ear caps) | the slides' irregular "Telephone"       |
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

Part = tuple  # ("poly", [(x, y), ...]) | ("circle", (cx, cy), r)


def rect(w: float, h: float, cx: float = 0.0, cy: float = 0.0) -> Part:
    """An axis-aligned w x h rectangle centred at (cx, cy)."""
    return ("poly", [(cx - w / 2, cy - h / 2), (cx + w / 2, cy - h / 2), (cx + w / 2, cy + h / 2),
                     (cx - w / 2, cy + h / 2)])


OBJECTS: dict[str, list[Part]] = {
    "box": [rect(8.0, 6.0)],
    "bar": [rect(16.0, 3.0)],
    "L": [rect(10.0, 3.0, 0.0, -2.5), rect(3.0, 8.0, -3.5, 3.0)],
    "disc": [("circle", (0.0, 0.0), 4.0)],
    "mug": [("circle", (0.0, 0.0), 4.0), rect(3.2, 1.0, 5.2, 1.6), rect(3.2, 1.0, 5.2, -1.6), rect(1.0, 4.2, 6.8, 0.0)],
    "telephone": [("poly", [(-6.0, -3.5), (6.0, -3.5), (4.5, 3.0), (-4.5, 3.0)]),
                  rect(11.0, 2.4, 0.0, 4.2), ("circle", (-5.5, 4.2), 2.0), ("circle", (5.5, 4.2), 2.0)],
}


@dataclass(frozen=True)
class ObjectSpec:
    """An object: its parts and its size (the radius of a disc around the origin that holds it)."""

    name: str
    parts: tuple[Part, ...]

    @property
    def radius(self) -> float:
        """max distance of any part's point from the object's origin (used for the torque scale r)."""
        far = 0.0
        for part in self.parts:
            if part[0] == "poly":
                far = max(far, float(np.max(np.hypot(*np.asarray(part[1]).T))))
            else:
                far = max(far, float(np.hypot(*part[1]) + part[2]))
        return far


def object_spec(name: str) -> ObjectSpec:
    """The catalogue's object ``name`` (``KeyError`` naming the allowed ones otherwise)."""
    if name not in OBJECTS:
        raise KeyError(f"object {name!r}: allowed objects are {', '.join(OBJECTS)}")
    return ObjectSpec(name, tuple(OBJECTS[name]))


def random_polygon(rng: np.random.Generator, n: int = 6, size: float = 5.0) -> ObjectSpec:
    """A random convex polygon (the hull of ``n`` points, at least a triangle): the fuzz tests' shapes."""
    from scipy.spatial import ConvexHull

    while True:
        pts = rng.uniform(-size, size, size=(max(n, 3), 2))
        hull = ConvexHull(pts)
        if hull.volume > 0.2 * size * size:  # not a sliver
            verts = pts[hull.vertices]
            verts = verts - verts.mean(axis=0)
            return ObjectSpec("random", (("poly", [tuple(map(float, v)) for v in verts]),))
