"""Saving maps: a PNG for people, PGM + YAML for ROS map_server, NPZ for programs.

The PNG encoder is written here (zlib + struct, RGB, one filter byte per row): the core
may not load Qt, and a map picture does not justify another dependency. Images are flipped
so that +y is up, as a person expects a map to be drawn. Every write is atomic.
"""

from __future__ import annotations

import io
import json
import math
import os
import struct
import zlib
from pathlib import Path

import numpy as np

from exmor.atomic import write_bytes_atomically, write_text_atomically
from exmor.file_kinds import PNG_MARK, PNG_SIGNATURE
from exmor.maps.base import GridMap, MapImage

EXPORT_SUFFIXES = (".png", ".pgm", ".npz")

UNKNOWN_RGB = (176, 184, 196)  # a cool grey: plainly neither free (light) nor obstacle
PATH_RGB = (214, 39, 40)
START_RGB = (44, 160, 44)
TARGET_PIXELS = 800  # small maps are scaled up to about this many pixels across
MIN_SCALE, MAX_SCALE = 2, 16

# ROS map_server's trinary reading (negate 0): occupancy = (255 - pixel) / 255.
ROS_OCCUPIED_THRESH = 0.65
ROS_FREE_THRESH = 0.196
PGM_OCCUPIED, PGM_FREE, PGM_UNKNOWN = 0, 254, 205  # what ROS map_saver writes


def _known(image: MapImage, known: np.ndarray | None) -> np.ndarray:
    return image.prob != 0.5 if known is None else np.asarray(known, dtype=bool)


def png_bytes(rgb: np.ndarray) -> bytes:
    """An 8-bit RGB PNG of `rgb` (height, width, 3), row 0 at the top, marked as ExmoR's
    (a later `--map-out` may replace it, exmor.file_kinds)."""
    rgb = np.ascontiguousarray(rgb, dtype=np.uint8)
    height, width, _ = rgb.shape
    if height == 0 or width == 0:
        raise ValueError("a PNG needs at least one pixel")
    raw = np.concatenate([np.zeros((height, 1), np.uint8), rgb.reshape(height, -1)], axis=1)

    def chunk(kind: bytes, data: bytes) -> bytes:
        return (struct.pack(">I", len(data)) + kind + data
                + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF))

    header = struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)
    return (PNG_SIGNATURE + chunk(b"IHDR", header) + chunk(PNG_MARK[:4], PNG_MARK[4:])
            + chunk(b"IDAT", zlib.compress(raw.tobytes(), 6)) + chunk(b"IEND", b""))


def scale_for(image: MapImage) -> int:
    """Pixels per cell: at least 2, more for small maps, at most 16."""
    ny, nx = image.shape
    return max(MIN_SCALE, min(MAX_SCALE, TARGET_PIXELS // max(nx, ny, 1)))


def render_rgb(image: MapImage, path_xy: np.ndarray | None = None,
               known: np.ndarray | None = None) -> np.ndarray:
    """The picture a person reads: obstacles dark, free light, unknown grey, the path in
    red from a green start; +y up."""
    shade = np.round(255.0 * (1.0 - np.clip(image.prob, 0.0, 1.0))).astype(np.uint8)
    rgb = np.repeat(shade[:, :, None], 3, axis=2)
    rgb[~_known(image, known)] = UNKNOWN_RGB
    scale = scale_for(image)
    rgb = np.repeat(np.repeat(rgb, scale, axis=0), scale, axis=1)[::-1]  # +y up
    if path_xy is not None and len(path_xy):
        _draw_path(rgb, image, np.asarray(path_xy, dtype=float).reshape(-1, 2), scale)
    return rgb


def _draw_path(rgb: np.ndarray, image: MapImage, path: np.ndarray, scale: int) -> None:
    height, width, _ = rgb.shape
    px_per_mm = scale / image.cell
    cols = (path[:, 0] - image.x0) * px_per_mm
    rows = height - (path[:, 1] - image.y0) * px_per_mm  # flipped: row 0 is the top
    points = [np.stack([cols[:1], rows[:1]], axis=1)]
    for k in range(len(path) - 1):
        steps = max(2, int(math.ceil(math.hypot(cols[k + 1] - cols[k],
                                                rows[k + 1] - rows[k]))) * 2)
        t = np.linspace(0.0, 1.0, steps)
        points.append(np.stack([cols[k] + t * (cols[k + 1] - cols[k]),
                                rows[k] + t * (rows[k + 1] - rows[k])], axis=1))
    pts = np.concatenate(points)
    thick = 1 if scale < 4 else 2
    for dc in range(thick):
        for dr in range(thick):
            c = np.floor(pts[:, 0]).astype(int) + dc
            r = np.floor(pts[:, 1]).astype(int) + dr
            ok = (c >= 0) & (c < width) & (r >= 0) & (r < height)
            rgb[r[ok], c[ok]] = PATH_RGB
    c0, r0 = int(math.floor(cols[0])), int(math.floor(rows[0]))
    half = max(2, scale)
    rgb[max(0, r0 - half):max(0, r0 + half), max(0, c0 - half):max(0, c0 + half)] = START_RGB


def save_png(path: str | os.PathLike[str], image: MapImage,
             path_xy: np.ndarray | None = None, known: np.ndarray | None = None) -> None:
    """A PNG of the map (see `render_rgb`); unknown = `known` False, or prob 0.5."""
    write_bytes_atomically(path, png_bytes(render_rgb(image, path_xy, known)))


def pgm_pixels(image: MapImage, known: np.ndarray | None = None) -> np.ndarray:
    """The trinary picture ROS reads, +y up: occupied black, free white, unknown 205."""
    pixels = np.full(image.shape, PGM_UNKNOWN, dtype=np.uint8)
    seen = _known(image, known)
    pixels[seen & (image.prob > ROS_OCCUPIED_THRESH)] = PGM_OCCUPIED
    pixels[seen & (image.prob < ROS_FREE_THRESH)] = PGM_FREE
    return pixels[::-1]


def ros_yaml(image_name: str, image: MapImage) -> str:
    """The map_server YAML for a PGM of `image`: metres, origin = the lower-left pixel."""
    return (f"image: {image_name}\n"
            f"resolution: {image.cell / 1000.0:.6g}\n"
            f"origin: [{image.x0 / 1000.0:.6g}, {image.y0 / 1000.0:.6g}, 0.0]\n"
            "negate: 0\n"
            f"occupied_thresh: {ROS_OCCUPIED_THRESH}\n"
            f"free_thresh: {ROS_FREE_THRESH}\n")


def save_pgm(path: str | os.PathLike[str], image: MapImage,
             known: np.ndarray | None = None) -> Path:
    """Write `path` (.pgm, binary P5) and the .yaml beside it; returns the YAML's path."""
    target = Path(path)
    pixels = pgm_pixels(image, known)
    height, width = pixels.shape
    header = f"P5\n# ExmoR map, {image.cell:g} mm cells\n{width} {height}\n255\n".encode("ascii")
    write_bytes_atomically(target, header + pixels.tobytes())
    yaml_path = target.with_suffix(".yaml")
    write_text_atomically(yaml_path, ros_yaml(target.name, image))
    return yaml_path


def save_npz(path: str | os.PathLike[str], grid_map: GridMap) -> None:
    """Every array of the map (its layers, values, probability, known) and its metadata
    (a JSON string under "metadata")."""
    image = grid_map.probability_image()
    arrays = {f"layer_{name}": array for name, array in grid_map.layers().items()}
    model = grid_map.model
    metadata = {
        "method": grid_map.method, "storage": grid_map.storage, "cell_mm": grid_map.cell,
        "x0_mm": image.x0, "y0_mm": image.y0, "updates": grid_map.updates,
        "dropped": grid_map.dropped,
        "model": {"cone_width_deg": model.cone_width_deg, "range_error": model.range_error,
                  "max_range": model.max_range, "min_range": model.min_range},
        "rows": "row 0 is the lowest y; cell [r, c] has its lower-left corner at "
                "(x0 + c*cell, y0 + r*cell) mm",
    }
    buffer = io.BytesIO()
    np.savez_compressed(buffer, prob=image.prob, known=grid_map.known_mask(),
                        values=grid_map.value_image(), metadata=np.array(json.dumps(metadata)),
                        **arrays)
    write_bytes_atomically(path, buffer.getvalue())


def save_map(path: str | os.PathLike[str], grid_map: GridMap,
             path_xy: np.ndarray | None = None) -> None:
    """Save `grid_map` in the format its suffix names: .png (with the path drawn),
    .pgm (+ .yaml) or .npz."""
    suffix = Path(path).suffix.lower()
    if suffix == ".png":
        save_png(path, grid_map.probability_image(), path_xy, grid_map.known_mask())
    elif suffix == ".pgm":
        save_pgm(path, grid_map.probability_image(), grid_map.known_mask())
    elif suffix == ".npz":
        save_npz(path, grid_map)
    else:
        raise ValueError(f"cannot save a map as {str(path)!r}: the name must end in "
                         f"{', '.join(EXPORT_SUFFIXES)}")
