"""Flat geometry: the shapes of an arena and its fast queries, poses and frames, the arc.

A leaf: stdlib and numpy only, nothing else of exmor, so the twin, the odometry, the maps,
the calibration and the session can all stand on it.

`shapes` holds polygons and circles, `scene` packs them for ray casting and clearance,
`local_view` keeps the part of a scene near a moving body, `frames` holds poses, the
transforms between the world, start and body frames, and the arc a differential drive
moves on.

One heading unit inside the program: RADIANS, counter-clockwise (from +x of the world, or
from the start heading in the start frame). Every computed heading is in radians: the
odometry's `Pose`, the twin's true pose and its `place()`, the start pose in the world, the
sensors' mounts, the map readings. math, numpy and every formula here take radians, and
the poses are updated by the thousand each run: a conversion in those formulas would cost
time and change last bits. Degrees are what people write and read, so they stay at the
edges, as the words a person gave: the start heading of a world file (`World.start`,
`World.start_pose` converts it once), a goal's heading (`Goal.heading_deg`, typed on the
command line or in the window and echoed back exactly), the rules' alpha, beta and phi, the
options' tolerances, the CSV log and the JSON result, the window's read-outs.
"""

from exmor.geometry.frames import (Pose, arc_end, arc_step, from_frame, into_frame,
                                   pose_into_frame, rotate, sinc, wrap_degrees, wrap_radians)
from exmor.geometry.local_view import LocalView
from exmor.geometry.scene import NO_HIT, RayHits, Scene
from exmor.geometry.shapes import (Circle, Polygon, Shape, box_polygon, polygon_area,
                                   polygon_is_simple, thick_segment)

__all__ = [
    "NO_HIT", "Circle", "LocalView", "Polygon", "Pose", "RayHits", "Scene", "Shape",
    "arc_end", "arc_step", "box_polygon", "from_frame", "into_frame", "polygon_area",
    "polygon_is_simple", "pose_into_frame", "rotate", "sinc", "thick_segment",
    "wrap_degrees", "wrap_radians",
]
