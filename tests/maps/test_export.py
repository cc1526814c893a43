"""The saved files can be read back: PNG (parsed by hand), PGM + YAML, NPZ."""

import json
import math
import struct
import zlib

import numpy as np
import pytest

from exmor.maps import MapImage, Reading, make_map
from exmor.maps.export import (PATH_RGB, PGM_FREE, PGM_OCCUPIED, PGM_UNKNOWN, UNKNOWN_RGB,
                               save_map, save_npz, save_pgm, save_png, scale_for)


def read_png(path):
    """Width, height and the (h, w, 3) pixels of an 8-bit RGB PNG with filter 0 rows."""
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    pos, chunks = 8, []
    while pos < len(data):
        (length,) = struct.unpack(">I", data[pos:pos + 4])
        kind, body = data[pos + 4:pos + 8], data[pos + 8:pos + 8 + length]
        (crc,) = struct.unpack(">I", data[pos + 8 + length:pos + 12 + length])
        assert crc == zlib.crc32(kind + body) & 0xFFFFFFFF
        chunks.append((kind, body))
        pos += 12 + length
    assert [k for k, _ in chunks][0] == b"IHDR" and chunks[-1][0] == b"IEND"
    width, height, depth, colour, _, _, _ = struct.unpack(">IIBBBBB", chunks[0][1])
    assert (depth, colour) == (8, 2)
    raw = zlib.decompress(b"".join(body for kind, body in chunks if kind == b"IDAT"))
    rows = np.frombuffer(raw, np.uint8).reshape(height, 1 + 3 * width)
    assert np.all(rows[:, 0] == 0)
    return width, height, rows[:, 1:].reshape(height, width, 3)


# 3 x 4 cells: the top row (highest y) is an obstacle, the bottom row free, one unknown.
PROB = np.array([
    [0.0, 0.0, 0.0, 0.0],
    [0.0, 0.5, 0.2, 0.0],
    [1.0, 1.0, 1.0, 0.9],
])
IMAGE = MapImage(PROB, x0=-10.0, y0=20.0, cell=5.0)


def test_png_shows_obstacles_dark_free_light_unknown_grey_with_y_up(tmp_path):
    target = tmp_path / "map.png"
    save_png(target, IMAGE)
    width, height, pixels = read_png(target)
    scale = scale_for(IMAGE)
    assert scale >= 2 and (width, height) == (4 * scale, 3 * scale)
    cell = pixels[::scale, ::scale]  # one pixel per cell, row 0 at the top
    assert np.all(cell[0, :3] == 0) and np.all(cell[0, 3] < 40)  # obstacles, top
    assert np.all(cell[2] == 255)  # free, bottom
    assert tuple(cell[1, 1]) == UNKNOWN_RGB
    assert np.all(cell[1, 2] == 204)  # 0.2 -> a light grey


def test_png_draws_the_path(tmp_path):
    target = tmp_path / "path.png"
    save_png(target, IMAGE, path_xy=np.array([[-8.0, 22.0], [8.0, 22.0], [8.0, 33.0]]))
    _, height, pixels = read_png(target)
    red = np.all(pixels == PATH_RGB, axis=2)
    assert red.any()
    rows, _ = np.nonzero(red)
    assert rows.max() >= height - 2 * scale_for(IMAGE)  # y = 22 is near the bottom


def test_large_maps_get_two_pixels_per_cell_small_ones_more():
    assert scale_for(MapImage(np.zeros((1000, 3000)), 0, 0, 5)) == 2
    assert scale_for(MapImage(np.zeros((10, 20)), 0, 0, 5)) == 16
    assert scale_for(MapImage(np.zeros((80, 100)), 0, 0, 5)) == 8


def test_pgm_and_yaml_as_map_server_reads_them(tmp_path):
    target = tmp_path / "arena.pgm"
    yaml_path = save_pgm(target, IMAGE)
    data = target.read_bytes()
    assert data.startswith(b"P5\n")
    lines = data.split(b"\n", 4)
    assert lines[1].startswith(b"#") and lines[2] == b"4 3" and lines[3] == b"255"
    pixels = np.frombuffer(lines[4], np.uint8).reshape(3, 4)
    assert pixels.tolist() == [
        [PGM_OCCUPIED] * 4,  # top row: y highest
        [PGM_FREE, PGM_UNKNOWN, PGM_UNKNOWN, PGM_FREE],  # 0.2 is between the thresholds
        [PGM_FREE] * 4,
    ]
    assert yaml_path == tmp_path / "arena.yaml"
    fields = dict(line.split(": ", 1) for line in yaml_path.read_text().splitlines())
    assert fields["image"] == "arena.pgm"
    assert float(fields["resolution"]) == pytest.approx(0.005)
    assert [float(v) for v in fields["origin"].strip("[]").split(",")] == \
        pytest.approx([-0.01, 0.02, 0.0])
    assert (fields["negate"], fields["occupied_thresh"], fields["free_thresh"]) == \
        ("0", "0.65", "0.196")


def some_map(method="elfes"):
    grid = make_map(method)
    grid.update([Reading(2.5, 2.5, 0.0, 30.0), Reading(2.5, 2.5, 1.5, math.inf)])
    return grid


@pytest.mark.parametrize("method", ["elfes", "beckerman-oblow"])
def test_npz_holds_every_array_and_the_metadata(tmp_path, method):
    grid = some_map(method)
    target = tmp_path / "map.npz"
    save_npz(target, grid)
    with np.load(target) as data:
        assert np.array_equal(data["prob"], grid.probability_image().prob)
        assert np.array_equal(data["known"], grid.known_mask())
        assert np.array_equal(data["values"], grid.value_image())
        for name, layer in grid.layers().items():
            assert np.array_equal(data[f"layer_{name}"], layer)
        meta = json.loads(str(data["metadata"]))
    image = grid.probability_image()
    assert meta["method"] == method and meta["storage"] == "dynamic"
    assert (meta["cell_mm"], meta["x0_mm"], meta["y0_mm"]) == (5.0, image.x0, image.y0)
    assert meta["updates"] == 1 and meta["model"]["cone_width_deg"] == 30.0


def test_save_map_goes_by_the_suffix_and_leaves_no_temporary_files(tmp_path):
    grid = some_map("borenstein-koren")
    for name in ("m.png", "m.pgm", "m.npz", "M.PNG"):
        save_map(tmp_path / name, grid, path_xy=np.array([[0.0, 0.0], [10.0, 0.0]]))
    assert sorted(p.name for p in tmp_path.iterdir()) == \
        ["M.PNG", "m.npz", "m.pgm", "m.png", "m.yaml"]
    read_png(tmp_path / "m.png")
    with pytest.raises(ValueError, match=r"\.png, \.pgm, \.npz"):
        save_map(tmp_path / "m.jpg", grid)
    assert not (tmp_path / "m.jpg").exists()
