"""Map file readers: ROS map_server YAML + PGM/PNG, MovingAI .map, occupancy images.

The real ROS maps (shipped in aahp/data/rosmaps, from Nav2 and AWS; see SOURCES.md there) are checked against cell
counts computed here independently from the raw PGM bytes and the YAML thresholds with the
map_server formula p = (255 - v) / 255. Broken files are written into tmp_path; every one must
raise aahp.MapFormatError naming the file, never a panic.
"""

from __future__ import annotations

import io
import math
import pickle
import struct
import zlib
from pathlib import Path

import numpy as np
import pytest
import yaml
from PIL import Image

import aahp
from aahp import maps

from aahp.random_maps import SHIPPED_DATA

# The maps shipped inside the package (Nav2 maps and the AWS warehouse PNG; SOURCES.md there).
DATA = SHIPPED_DATA
SHIPPED_ROSMAPS = DATA / "rosmaps"
ROSMAPS = sorted(SHIPPED_ROSMAPS.glob("*.yaml"))

GOOD_YAML = {
    "image": "m.pgm",
    "resolution": 0.5,
    "origin": [1.0, -2.0, 0.0],
    "negate": 0,
    "occupied_thresh": 0.65,
    "free_thresh": 0.196,
}


# ---- an independent reading of the raw bytes --------------------------------------------------


def raw_p5(path: Path) -> np.ndarray:
    """Pixels of an 8-bit binary PGM, rows top to bottom: a deliberately separate parser."""
    data = path.read_bytes()
    fields: list[bytes] = []
    i = 2
    while len(fields) < 3:
        if data[i : i + 1] == b"#":
            i = data.index(b"\n", i) + 1
        elif data[i : i + 1].isspace():
            i += 1
        else:
            j = i
            while not data[j : j + 1].isspace():
                j += 1
            fields.append(data[i:j])
            i = j
    w, h, maxval = (int(f) for f in fields)
    assert data[:2] == b"P5" and maxval == 255
    return np.frombuffer(data[i + 1 : i + 1 + w * h], dtype=np.uint8).reshape(h, w)


def expected_counts(yaml_path: Path) -> tuple[int, int, int, np.ndarray]:
    meta = yaml.safe_load(yaml_path.read_text())
    assert meta.get("mode", "trinary") == "trinary" and meta["negate"] == 0
    p = 1.0 - raw_shade(yaml_path.parent / meta["image"])  # (255 - v) / 255; a PNG's channel mean
    occupied = p > meta["occupied_thresh"]
    free = p < meta["free_thresh"]
    unknown = ~occupied & ~free
    return int(free.sum()), int(occupied.sum()), int(unknown.sum()), occupied


@pytest.mark.parametrize("yaml_path", ROSMAPS, ids=lambda p: p.stem)
def test_ros_maps_load_with_the_cell_counts_their_yaml_implies(yaml_path: Path) -> None:
    free, occupied, unknown, occupied_image = expected_counts(yaml_path)
    m = maps.read_ros_map(yaml_path)
    assert m.occupancy.dtype == np.int8
    assert int((m.occupancy == 0).sum()) == free
    assert int((m.occupancy == 100).sum()) == occupied
    assert int((m.occupancy == -1).sum()) == unknown
    assert free + occupied + unknown == m.occupancy.size
    # Image row y is map row h - 1 - y.
    np.testing.assert_array_equal(m.occupancy[::-1] == 100, occupied_image)
    meta = yaml.safe_load(yaml_path.read_text())
    assert m.resolution == float(meta["resolution"])
    assert m.origin == tuple(float(x) for x in meta["origin"])


@pytest.mark.parametrize("yaml_path", ROSMAPS, ids=lambda p: p.stem)
def test_ros_map_worlds(yaml_path: Path) -> None:
    free, occupied, unknown, _ = expected_counts(yaml_path)
    m = maps.read_ros_map(yaml_path)
    rows, cols = m.occupancy.shape
    w = aahp.World.from_ros_map(yaml_path)
    assert w.origin == m.origin[:2]
    assert w.size == pytest.approx((cols * m.resolution, rows * m.resolution), rel=1e-12)
    assert w.grid is not None and int(w.grid.occupied.sum()) == occupied + unknown
    # The world's obstacles are exactly the blocked cells: rasterising gives them back.
    back = w.rasterize(m.resolution)
    np.testing.assert_array_equal(back.occupied, w.grid.occupied)
    w_free = aahp.World.from_ros_map(yaml_path, unknown="free")
    assert w_free.grid is not None and int(w_free.grid.occupied.sum()) == occupied
    assert free == int((~w.grid.occupied).sum())
    with pytest.raises(aahp.UnknownMethodError):
        aahp.World.from_ros_map(yaml_path, unknown="maybe")


def test_ros_map_lidar_sees_the_walls_of_ten_by_ten() -> None:
    w = aahp.World.from_ros_map(DATA / "rosmaps" / "TenByTen.yaml")
    m = maps.read_ros_map(DATA / "rosmaps" / "TenByTen.yaml")
    # Every free cell centre has positive clearance, every blocked one zero.
    rows, cols = m.occupancy.shape
    centres = np.array([[c + 0.5, r + 0.5] for r in range(rows) for c in range(cols)])
    blocked = (m.occupancy != 0).reshape(-1)
    c = w.clearance(centres)
    assert np.all(c[blocked] == 0.0) and np.all(c[~blocked] > 0.0)


# ---- writing small maps -----------------------------------------------------------------------


def write_map(tmp_path: Path, pgm: bytes, **fields: object) -> Path:
    meta = {**GOOD_YAML, **fields}
    meta = {k: v for k, v in meta.items() if v is not _DROP}
    (tmp_path / "m.pgm").write_bytes(pgm)
    y = tmp_path / "m.yaml"
    y.write_text(yaml.safe_dump(meta))
    return y


_DROP = object()
P2_SMALL = b"P2\n# a comment\n4 2\n# another\n255\n0 100 205 254\n255 50 163 10\n"


def test_plain_pgm_with_comments_and_the_three_modes(tmp_path: Path) -> None:
    y = write_map(tmp_path, P2_SMALL)
    m = maps.read_ros_map(y)
    p = (255 - np.array([[0, 100, 205, 254], [255, 50, 163, 10]])) / 255
    expect = np.where(p > 0.65, 100, np.where(p < 0.196, 0, -1))[::-1]
    np.testing.assert_array_equal(m.occupancy, expect)
    assert m.origin == (1.0, -2.0, 0.0) and m.resolution == 0.5
    # Scale: the band between the thresholds is mapped linearly to 0..100.
    s = maps.read_ros_map(write_map(tmp_path, P2_SMALL, mode="scale")).occupancy
    mid = (p >= 0.196) & (p <= 0.65)
    scaled = np.rint((p - 0.196) / (0.65 - 0.196) * 100)
    np.testing.assert_array_equal(s[::-1][mid], scaled[mid])
    np.testing.assert_array_equal(s[::-1][~mid], expect[::-1][~mid])
    # Raw: the value itself when in 0..100, else unknown.
    r = maps.read_ros_map(write_map(tmp_path, P2_SMALL, mode="raw")).occupancy[::-1]
    v = np.array([[0, 100, 205, 254], [255, 50, 163, 10]])
    np.testing.assert_array_equal(r, np.where(v <= 100, v, -1))
    # Negate: p = v / 255.
    n = maps.read_ros_map(write_map(tmp_path, P2_SMALL, negate=1)).occupancy[::-1]
    pn = v / 255
    np.testing.assert_array_equal(n, np.where(pn > 0.65, 100, np.where(pn < 0.196, 0, -1)))
    assert maps.read_ros_map(write_map(tmp_path, P2_SMALL, negate=True)).occupancy.shape == (2, 4)


def test_binary_pgm_equals_plain_pgm_and_16_bit_is_scaled(tmp_path: Path) -> None:
    v = np.array([[0, 100, 205, 254], [255, 50, 163, 10]], dtype=np.uint8)
    p5 = b"P5 4 2 255\n" + v.tobytes()
    a = maps.read_ros_map(write_map(tmp_path, p5)).occupancy
    b = maps.read_ros_map(write_map(tmp_path, P2_SMALL)).occupancy
    np.testing.assert_array_equal(a, b)
    v16 = (v.astype(np.uint32) * 257).astype(">u2")
    p5_16 = b"P5\n4 2\n65535\n" + v16.tobytes()
    c = maps.read_ros_map(write_map(tmp_path, p5_16)).occupancy
    np.testing.assert_array_equal(c, b)
    vals, maxval = maps.read_pgm(tmp_path / "m.pgm")
    assert maxval == 65535 and vals.dtype == np.uint16 and vals.shape == (2, 4)


def test_png_images_via_pillow(tmp_path: Path) -> None:
    v = np.array([[0, 100, 205, 254], [255, 50, 163, 10]], dtype=np.uint8)
    Image.fromarray(v).save(tmp_path / "m.png")
    y = write_map(tmp_path, P2_SMALL, image="m.png")
    np.testing.assert_array_equal(
        maps.read_ros_map(y).occupancy, maps.read_ros_map(write_map(tmp_path, P2_SMALL)).occupancy
    )
    # RGB: the mean of the channels.
    rgb = np.stack([v, v, v], axis=-1)
    Image.fromarray(rgb).save(tmp_path / "rgb.png")
    occ = maps.read_occupancy_image(tmp_path / "rgb.png")
    np.testing.assert_array_equal(occ, maps.read_ros_map(y).occupancy)
    # Scale mode: transparent pixels are unknown.
    rgba = np.dstack([rgb, np.full(v.shape, 255, np.uint8)])
    rgba[0, 0, 3] = 0
    Image.fromarray(rgba).save(tmp_path / "rgba.png")
    s = maps.read_occupancy_image(tmp_path / "rgba.png", mode="scale")
    assert s[1, 0] == -1 and s[0, 0] == 0  # image row 0 is the top map row
    w = aahp.World.from_image(tmp_path / "m.png", resolution=0.25, origin=(2.0, 3.0))
    assert w.size == (1.0, 0.5) and w.origin == (2.0, 3.0)
    assert w.grid is not None
    np.testing.assert_array_equal(w.grid.occupied, maps.read_ros_map(y).occupancy != 0)


# ---- malformed ROS maps -----------------------------------------------------------------------


def bad_yaml_cases() -> list[tuple[str, dict[str, object]]]:
    cases: list[tuple[str, dict[str, object]]] = [
        (f"missing {k}", {k: _DROP}) for k in GOOD_YAML
    ]
    cases += [
        ("extra field", {"colour": "blue"}),
        ("negative resolution", {"resolution": -0.05}),
        ("zero resolution", {"resolution": 0}),
        ("nan resolution", {"resolution": float("nan")}),
        ("string resolution", {"resolution": "fine"}),
        ("bool resolution", {"resolution": True}),
        ("origin of 2", {"origin": [0.0, 0.0]}),
        ("origin of 4", {"origin": [0.0, 0.0, 0.0, 0.0]}),
        ("origin not a list", {"origin": 3.0}),
        ("origin with text", {"origin": [0.0, "x", 0.0]}),
        ("negate 2", {"negate": 2}),
        ("negate text", {"negate": "no"}),
        ("occupied_thresh above 1", {"occupied_thresh": 1.5}),
        ("free_thresh negative", {"free_thresh": -0.1}),
        ("free above occupied", {"free_thresh": 0.8}),
        ("bad mode", {"mode": "binary"}),
        ("empty image", {"image": ""}),
        ("image not a string", {"image": 42}),
        ("missing image file", {"image": "nowhere.pgm"}),
    ]
    return cases


@pytest.mark.parametrize("what,fields", bad_yaml_cases(), ids=[c[0] for c in bad_yaml_cases()])
def test_bad_yaml_is_rejected_naming_the_file(
    tmp_path: Path, what: str, fields: dict[str, object]
) -> None:
    y = write_map(tmp_path, P2_SMALL, **fields)
    with pytest.raises(aahp.MapFormatError) as e:
        aahp.World.from_ros_map(y)
    culprit = "nowhere.pgm" if what == "missing image file" else "m.yaml"
    assert culprit in str(e.value), str(e.value)


@pytest.mark.parametrize(
    "text",
    [b"image: [unclosed\n", b"- just\n- a list\n", b"", b"\x00\xff\xfe garbage"],
    ids=["syntax", "list", "empty", "binary"],
)
def test_unparseable_yaml(tmp_path: Path, text: bytes) -> None:
    y = tmp_path / "broken.yaml"
    y.write_bytes(text)
    with pytest.raises(aahp.MapFormatError, match="broken.yaml"):
        maps.read_ros_map(y)


def test_missing_yaml_file(tmp_path: Path) -> None:
    with pytest.raises(aahp.MapFormatError, match="absent.yaml"):
        aahp.World.from_ros_map(tmp_path / "absent.yaml")


BAD_PGM = {
    "wrong magic": b"P6\n4 2\n255\n" + bytes(24),
    "not an image": b"hello world",
    "truncated header": b"P5\n4 2\n",
    "non-digit header": b"P5\n4 x\n255\n" + bytes(8),
    "zero width": b"P5\n0 2\n255\n",
    "maxval zero": b"P5\n4 2\n0\n" + bytes(8),
    "maxval too big": b"P5\n4 2\n70000\n" + bytes(16),
    "truncated P5": b"P5\n4 2\n255\n" + bytes(7),
    "truncated 16-bit P5": b"P5\n4 2\n65535\n" + bytes(15),
    "extra P5 data": b"P5\n4 2\n255\n" + bytes(9),
    "no whitespace after maxval": b"P5\n4 2\n255",
    "too few P2 values": b"P2\n4 2\n255\n1 2 3 4 5 6 7\n",
    "too many P2 values": b"P2\n4 2\n255\n1 2 3 4 5 6 7 8 9\n",
    "P2 value above maxval": b"P2\n4 2\n100\n1 2 3 4 5 6 7 101\n",
    "P5 value above maxval": b"P5\n4 2\n100\n" + bytes([1, 2, 3, 4, 5, 6, 7, 200]),
    "P2 text value": b"P2\n4 2\n255\n1 2 3 4 5 6 7 x\n",
}


@pytest.mark.parametrize("what", sorted(BAD_PGM))
def test_bad_pgm_is_rejected_naming_the_image(tmp_path: Path, what: str) -> None:
    y = write_map(tmp_path, BAD_PGM[what])
    with pytest.raises(aahp.MapFormatError, match="m.pgm"):
        maps.read_ros_map(y)


MORE_BAD_PGM = {
    "P2 negative value": b"P2\n2 1\n255\n-1 3\n",
    "16-bit P5 value above maxval": b"P5\n2 1\n1000\n" + bytes([0, 1, 0x07, 0xD0]),
    "extra 16-bit P5 data": b"P5\n2 1\n1000\n" + bytes(5),
    "P2 without data": b"P2\n2 1\n255\n",
    "P2 comment hiding a value": b"P2\n2 1\n255\n1 # 2\n",
    "PGM with a PNG inside": b"\x89PNG\r\n\x1a\n",
}


@pytest.mark.parametrize("what", sorted(MORE_BAD_PGM))
def test_more_bad_pgm_is_rejected_naming_the_image_and_the_yaml(tmp_path: Path, what: str) -> None:
    y = write_map(tmp_path, MORE_BAD_PGM[what])
    with pytest.raises(aahp.MapFormatError) as e:
        maps.read_ros_map(y)
    msg = str(e.value)
    assert msg.startswith(str(tmp_path / "m.pgm")) and str(y) in msg, msg


def test_truncated_png_is_rejected(tmp_path: Path) -> None:
    buf = io.BytesIO()
    Image.fromarray(np.zeros((64, 64), np.uint8)).save(buf, format="PNG")
    (tmp_path / "cut.png").write_bytes(buf.getvalue()[: len(buf.getvalue()) // 2])
    y = write_map(tmp_path, P2_SMALL, image="cut.png")
    with pytest.raises(aahp.MapFormatError, match="cut.png"):
        maps.read_ros_map(y)
    with pytest.raises(aahp.MapFormatError, match="cut.png"):
        aahp.World.from_image(tmp_path / "cut.png", resolution=1.0)


def test_image_reader_arguments(tmp_path: Path) -> None:
    f = tmp_path / "a.pgm"
    f.write_bytes(P2_SMALL)
    with pytest.raises(aahp.UnknownMethodError):
        maps.read_occupancy_image(f, mode="fancy")
    with pytest.raises(aahp.MapFormatError):
        maps.read_occupancy_image(f, occupied_thresh=0.1, free_thresh=0.5)
    with pytest.raises(aahp.InvalidValueError):
        aahp.World.from_image(f, resolution=-1.0)
    with pytest.raises(aahp.MapFormatError, match="nothing.png"):
        aahp.World.from_image(tmp_path / "nothing.png", resolution=1.0)


# ---- MovingAI ---------------------------------------------------------------------------------

GOOD_MOVINGAI = "type octile\nheight 3\nwidth 5\nmap\n..@T.\nGS.W.\n.O...\n"


def test_movingai_reading_rules(tmp_path: Path) -> None:
    f = tmp_path / "m.map"
    f.write_text(GOOD_MOVINGAI)
    b = maps.read_movingai(f)
    expect = [[c not in ".GS" for c in row] for row in ["..@T.", "GS.W.", ".O..."]]
    assert b.dtype == np.bool_ and b.tolist() == expect
    # CRLF line ends and trailing blank lines.
    g = tmp_path / "crlf.map"
    g.write_bytes(GOOD_MOVINGAI.replace("\n", "\r\n").encode() + b"\r\n\r\n")
    np.testing.assert_array_equal(maps.read_movingai(g), b)
    w = aahp.World.from_movingai(f, cell_size=2.0)
    assert w.size == (10.0, 6.0) and w.origin == (0.0, 0.0)
    # The .scen cell (x, y) = (2, 0) is '@': its centre is inside an obstacle.
    assert w.clearance(((2 + 0.5) * 2.0, (0 + 0.5) * 2.0)) == 0.0
    assert w.clearance(((0 + 0.5) * 2.0, (0 + 0.5) * 2.0)) > 0.0


BAD_MOVINGAI = {
    "wrong type": GOOD_MOVINGAI.replace("type octile", "type hexagonal"),
    "no type": GOOD_MOVINGAI.replace("type octile\n", ""),
    "no map line": GOOD_MOVINGAI.replace("map\n", ""),
    "height text": GOOD_MOVINGAI.replace("height 3", "height three"),
    "width twice": GOOD_MOVINGAI.replace("height 3", "width 3"),
    "short row": GOOD_MOVINGAI.replace("GS.W.", "GS.W"),
    "long row": GOOD_MOVINGAI.replace("GS.W.", "GS.W.."),
    "too few rows": GOOD_MOVINGAI.replace(".O...\n", ""),
    "too many rows": GOOD_MOVINGAI + "....\n",
    "zero height": "type octile\nheight 0\nwidth 5\nmap\n",
    "empty": "",
}


@pytest.mark.parametrize("what", sorted(BAD_MOVINGAI))
def test_bad_movingai_is_rejected_naming_the_file(tmp_path: Path, what: str) -> None:
    f = tmp_path / "bad.map"
    f.write_text(BAD_MOVINGAI[what])
    with pytest.raises(aahp.MapFormatError, match="bad.map"):
        aahp.World.from_movingai(f)


def test_non_ascii_movingai(tmp_path: Path) -> None:
    f = tmp_path / "bad.map"
    f.write_bytes(GOOD_MOVINGAI.replace("@", "é").encode("utf-8"))
    with pytest.raises(aahp.MapFormatError, match="bad.map"):
        maps.read_movingai(f)


@pytest.mark.parametrize(
    "map_path", sorted((DATA / "movingai").glob("*.map")), ids=lambda p: p.stem
)
def test_movingai_benchmark_maps(map_path: Path) -> None:
    lines = map_path.read_text().splitlines()
    height = int(lines[1].split()[1])
    width = int(lines[2].split()[1])
    grid = lines[4 : 4 + height]
    passable = sum(row.count(".") + row.count("G") + row.count("S") for row in grid)
    b = maps.read_movingai(map_path)
    assert b.shape == (height, width)
    assert int((~b).sum()) == passable
    w = aahp.World.from_movingai(map_path)
    assert w.size == (float(width), float(height))
    assert w.grid is not None and len(w.obstacles) < int(b.sum())


def test_occupancy_to_blocked() -> None:
    occ = np.array([[-1, 0, 1, 99, 100]], dtype=np.int8)
    assert maps.occupancy_to_blocked(occ).tolist() == [[True, False, False, False, True]]
    assert maps.occupancy_to_blocked(occ, unknown="free").tolist() == [
        [False, False, False, False, True]
    ]
    assert maps.occupancy_to_blocked(occ, lethal=50).tolist() == [[True, False, False, True, True]]
    with pytest.raises(aahp.MapFormatError):
        maps.occupancy_to_blocked(np.zeros((2, 2), dtype=float))


# ---- Pillow reads what map_server reads: literal expectations from the bytes written -----------


def test_16_bit_binary_pgm_keeps_16_bit_precision(tmp_path: Path) -> None:
    # Samples 0, 255, 0x8000, 0xFFFF. Shade s = v / 65535, so in raw mode round(255 s) is
    # 0, round(0.9922) = 1, round(127.502) = 128 and 255 (> 100: unknown). A reader that kept
    # only the high byte would give 0 for the second sample.
    f = tmp_path / "m16.pgm"
    f.write_bytes(b"P5\n4 1\n65535\n" + bytes([0x00, 0x00, 0x00, 0xFF, 0x80, 0x00, 0xFF, 0xFF]))
    v, top = maps.read_pgm(f)
    assert (v.tolist(), top) == ([[0, 255, 32768, 65535]], 65535)
    assert maps.read_occupancy_image(f, mode="raw").tolist() == [[0, 1, -1, -1]]
    # Trinary: p = 1 - s = 1, 0.99611, 0.49999, 0 -> occupied, occupied, unknown, free.
    assert maps.read_occupancy_image(f).tolist() == [[100, 100, -1, 0]]


def test_plain_pgm_16_bit_and_odd_maxvals_are_rescaled_like_map_server(tmp_path: Path) -> None:
    # P2 with maxval 1000: Pillow rescales to 0..65535, round(500 / 1000 * 65535) = 32768.
    f = tmp_path / "p2.pgm"
    f.write_bytes(b"P2\n# size\n3 # inline\n1\n1000\n0 # mid\n500\n1000\n")
    v, top = maps.read_pgm(f)
    assert (v.tolist(), top) == ([[0, 32768, 65535]], 65535)
    assert maps.read_occupancy_image(f).tolist() == [[100, -1, 0]]
    # P5 with maxval 100: 8-bit, rescaled to 0..255: 0, round(127.5) = 128, 255.
    g = tmp_path / "p5.pgm"
    g.write_bytes(b"P5 3 1 100\n" + bytes([0, 50, 100]))
    v, top = maps.read_pgm(g)
    assert (v.tolist(), top) == ([[0, 128, 255]], 255)
    # 8-bit P2 and P5 with the same samples agree exactly; rows come out bottom first.
    a, b = tmp_path / "a.pgm", tmp_path / "b.pgm"
    a.write_bytes(b"P2\n2 2\n255\n0 255\n128 40\n")
    b.write_bytes(b"P5\n2 2\n255\n" + bytes([0, 255, 128, 40]))
    # p = 1, 0, 0.498, 0.843 -> 100, 0, -1, 100; the last file row is map row 0.
    assert maps.read_occupancy_image(a).tolist() == [[-1, 100], [100, 0]]
    assert maps.read_occupancy_image(b).tolist() == [[-1, 100], [100, 0]]


def test_png_modes_literal(tmp_path: Path) -> None:
    # Grey: 0 -> occupied, 255 -> free, 128 -> p = 0.498 unknown.
    Image.fromarray(np.array([[0, 255, 128]], np.uint8)).save(tmp_path / "l.png")
    assert maps.read_occupancy_image(tmp_path / "l.png").tolist() == [[100, 0, -1]]
    # RGB: the channel mean. (255, 0, 0): mean 85, p = 2/3 > 0.65 occupied; (255, 255, 0):
    # mean 170, p = 1/3 unknown; (255, 255, 255) free.
    rgb = np.array([[[255, 0, 0], [255, 255, 0], [255, 255, 255]]], np.uint8)
    Image.fromarray(rgb).save(tmp_path / "rgb.png")
    assert maps.read_occupancy_image(tmp_path / "rgb.png").tolist() == [[100, -1, 0]]
    # RGBA, trinary: alpha joins the mean. White with alpha 0: mean 191.25, p = 0.25 unknown;
    # white with alpha 255 free. Scale: the transparent pixel is unknown, the opaque one free.
    rgba = np.array([[[255, 255, 255, 0], [255, 255, 255, 255]]], np.uint8)
    Image.fromarray(rgba).save(tmp_path / "rgba.png")
    assert maps.read_occupancy_image(tmp_path / "rgba.png").tolist() == [[-1, 0]]
    assert maps.read_occupancy_image(tmp_path / "rgba.png", mode="scale").tolist() == [[-1, 0]]
    # Grey + alpha: (0, 255) -> channels (0, 0, 0, 255), mean 63.75, p = 0.75 occupied.
    la = Image.fromarray(np.array([[[0, 255], [255, 255]]], np.uint8))
    assert la.mode == "LA"
    la.save(tmp_path / "la.png")
    assert maps.read_occupancy_image(tmp_path / "la.png").tolist() == [[100, 0]]
    # Palette: index 0 black, index 1 white.
    pal = Image.new("P", (3, 1))
    pal.putpalette([0, 0, 0, 255, 255, 255])
    pal.putdata([1, 0, 1])
    pal.save(tmp_path / "p.png")
    assert maps.read_occupancy_image(tmp_path / "p.png").tolist() == [[0, 100, 0]]
    # 16-bit grey PNG: raw mode round(255 v / 65535): 0, 1 (v = 255), 255 -> unknown.
    Image.fromarray(np.array([[0, 255, 65535]], np.uint16)).save(tmp_path / "i16.png")
    assert maps.read_occupancy_image(tmp_path / "i16.png", mode="raw").tolist() == [[0, 1, -1]]


def test_a_pgm_name_must_hold_a_pgm_but_other_names_are_read_by_content(tmp_path: Path) -> None:
    # The same PGM bytes under another name load; PPM colour data under a .pgm name is refused.
    (tmp_path / "m.img").write_bytes(b"P5\n2 1\n255\n" + bytes([0, 255]))
    assert maps.read_occupancy_image(tmp_path / "m.img").tolist() == [[100, 0]]
    (tmp_path / "c.pgm").write_bytes(b"P6\n1 1\n255\n" + bytes(3))
    with pytest.raises(aahp.MapFormatError, match="c.pgm.*not a PGM"):
        maps.read_occupancy_image(tmp_path / "c.pgm")
    # read_pgm reads only PGMs, whatever the name.
    Image.fromarray(np.zeros((1, 1), np.uint8)).save(tmp_path / "x.img", format="PNG")
    with pytest.raises(aahp.MapFormatError, match="x.img: not a PGM"):
        maps.read_pgm(tmp_path / "x.img")


# ---- huge and missing files -----------------------------------------------------------------


def png_header_only(width: int, height: int) -> bytes:
    """A PNG (8-bit grey) whose IHDR says ``width x height`` and whose one IDAT chunk holds a
    few compressed bytes: nowhere near the pixels the header promises."""

    def chunk(kind: bytes, body: bytes) -> bytes:
        crc = struct.pack(">I", zlib.crc32(kind + body))
        return struct.pack(">I", len(body)) + kind + body + crc

    ihdr = struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 0)
    return (
        b"\x89PNG\r\n\x1a\n"
        + chunk(b"IHDR", ihdr)
        + chunk(b"IDAT", zlib.compress(bytes(16)))
        + chunk(b"IEND", b"")
    )


@pytest.mark.parametrize(
    "name,data",
    [
        ("huge.pgm", b"P5\n20000 20000\n255\n"),
        ("wide.pgm", b"P5\n4000000000 1\n255\n"),
        ("huge.png", png_header_only(30000, 30000)),
        ("big.png", png_header_only(10000, 10000)),  # over Pillow's warning limit only
    ],
)
@pytest.mark.filterwarnings("ignore::PIL.Image.DecompressionBombWarning")
def test_huge_images_are_refused_from_their_header(tmp_path: Path, name: str, data: bytes) -> None:
    # The files hold no pixel data: a decoder would report truncation, not the size.
    y = write_map(tmp_path, b"", image=name)
    (tmp_path / name).write_bytes(data)
    with pytest.raises(aahp.MapFormatError, match="too large") as e:
        aahp.World.from_ros_map(y)
    assert str(e.value).startswith(str(tmp_path / name)) and str(y) in str(e.value)


def test_pixel_limit_follows_pillows_setting(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    assert maps.pixel_limit() == min(aahp.grid.MAX_CELLS, Image.MAX_IMAGE_PIXELS)
    monkeypatch.setattr(Image, "MAX_IMAGE_PIXELS", 10)
    assert maps.pixel_limit() == 10
    (tmp_path / "ok.pgm").write_bytes(b"P5 5 2 255\n" + bytes(10))
    (tmp_path / "big.pgm").write_bytes(b"P5 11 1 255\n" + bytes(11))
    assert maps.read_occupancy_image(tmp_path / "ok.pgm").shape == (2, 5)
    with pytest.warns(Image.DecompressionBombWarning), pytest.raises(
        aahp.MapFormatError, match="big.pgm: image too large"
    ):
        maps.read_occupancy_image(tmp_path / "big.pgm")
    monkeypatch.setattr(Image, "MAX_IMAGE_PIXELS", None)
    assert maps.pixel_limit() == aahp.grid.MAX_CELLS


def test_huge_yaml_and_movingai_files_are_refused(tmp_path: Path) -> None:
    y = tmp_path / "big.yaml"
    y.write_text("# padding\n" * 200_000)
    with pytest.raises(aahp.MapFormatError, match="big.yaml: map YAML file too large"):
        maps.read_ros_map(y)
    f = tmp_path / "huge.map"
    f.write_text("type octile\nheight 100000\nwidth 100000\nmap\n")
    with pytest.raises(aahp.MapFormatError, match="huge.map: map too large"):
        maps.read_movingai(f)


def test_missing_image_names_the_yaml_and_the_path_tried(tmp_path: Path) -> None:
    absent = tmp_path / "elsewhere" / "office.pgm"
    y = write_map(tmp_path, P2_SMALL, image=str(absent))
    with pytest.raises(aahp.MapFormatError) as e:
        aahp.World.from_ros_map(y)
    msg = str(e.value)
    assert msg.startswith(f"{y}: image file {absent} does not exist"), msg
    # A relative path is tried from the YAML file's directory.
    y2 = write_map(tmp_path, P2_SMALL, image="maps/office.pgm")
    with pytest.raises(aahp.MapFormatError) as e:
        aahp.World.from_ros_map(y2)
    assert str(e.value).startswith(f"{y2}: image file {tmp_path / 'maps' / 'office.pgm'} does")
    # A directory is not an image.
    (tmp_path / "adir").mkdir()
    with pytest.raises(aahp.MapFormatError, match="is not a regular file"):
        maps.read_ros_map(write_map(tmp_path, P2_SMALL, image="adir"))


# ---- any origin yaw --------------------------------------------------------------------------

# A 5 x 3 picture (file rows top to bottom); 0 = black (occupied), 255 = white (free).
YAW_PICTURE = np.array(
    [
        [0, 255, 255, 255, 255],
        [0, 0, 255, 255, 0],
        [255, 255, 255, 0, 0],
    ],
    dtype=np.uint8,
)
YAW_RES, YAW_X0, YAW_Y0 = 0.5, 2.0, -1.0


def yaw_map(tmp_path: Path, yaw: float) -> Path:
    h, w = YAW_PICTURE.shape
    pgm = f"P5\n{w} {h}\n255\n".encode() + YAW_PICTURE.tobytes()
    return write_map(tmp_path, pgm, origin=[YAW_X0, YAW_Y0, yaw], resolution=YAW_RES)


def picture_cell_to_world(y_img: int, x_img: int, du: float, dv: float, yaw: float) -> tuple:
    """World point of the picture pixel (y_img, x_img) at offset (du, dv) in cells from its
    lower-left corner, written out from map_server's definition (image row 0 is the top)."""
    row = YAW_PICTURE.shape[0] - 1 - y_img
    u, v = (x_img + du) * YAW_RES, (row + dv) * YAW_RES
    return (
        YAW_X0 + math.cos(yaw) * u - math.sin(yaw) * v,
        YAW_Y0 + math.sin(yaw) * u + math.cos(yaw) * v,
    )


@pytest.mark.parametrize(
    "yaw", [0.0, math.pi / 2, math.pi, -math.pi / 2, 3.14, -1.0, 0.3, 2 * math.pi + 1e-10]
)
def test_cells_land_at_the_rotated_position(tmp_path: Path, yaw: float) -> None:
    w = aahp.World.from_ros_map(yaw_map(tmp_path, yaw))
    h_img, w_img = YAW_PICTURE.shape
    for y_img in range(h_img):
        for x_img in range(w_img):
            # The centre and a point near each corner of the pixel, inside it.
            for du, dv in ((0.5, 0.5), (0.05, 0.05), (0.95, 0.05), (0.95, 0.95), (0.05, 0.95)):
                c = w.clearance(picture_cell_to_world(y_img, x_img, du, dv, yaw))
                if YAW_PICTURE[y_img, x_img] == 0:
                    assert c == 0.0, (y_img, x_img, du, dv)
                else:
                    assert c > 0.0, (y_img, x_img, du, dv)
    # The world is the bounding box of the four rotated map corners.
    offsets = ((0, 0), (w_img, 0), (w_img, h_img), (0, h_img))
    corners = np.array([picture_cell_to_world(h_img - 1, 0, du, dv, yaw) for du, dv in offsets])
    np.testing.assert_allclose(w.bounds, (*corners.min(axis=0), *corners.max(axis=0)), atol=1e-12)
    # A pickled world (as sent to worker processes) answers the same.
    pts = np.random.default_rng(3).uniform(w.bounds[:2], w.bounds[2:], (500, 2))
    np.testing.assert_array_equal(pickle.loads(pickle.dumps(w)).clearance(pts), w.clearance(pts))
    axis_aligned = min(abs(yaw - k * math.pi / 2) for k in range(-4, 5)) <= 1e-9
    assert (w.grid is not None) == axis_aligned
    if axis_aligned:
        assert w.grid.resolution == YAW_RES and int(w.grid.occupied.sum()) == 6
    else:
        # Outside the rotated map, inside its bounding box: blocked. Just inside a free pixel's
        # outer corner: free.
        x0, y0, x1, y1 = w.bounds
        e = 1e-6
        box_corners = [(x0 + e, y0 + e), (x1 - e, y0 + e), (x1 - e, y1 - e), (x0 + e, y1 - e)]
        assert all(w.clearance(p) == 0.0 for p in box_corners)


@pytest.mark.parametrize("yaw", [0.0, math.pi / 2, math.pi, 3.14, -1.0])
def test_rays_along_the_rotated_map_axes(tmp_path: Path, yaw: float) -> None:
    w = aahp.World.from_ros_map(yaw_map(tmp_path, yaw))
    # From the centre of the free pixel (y_img=2, x_img=2), along the map's +u axis, the ray
    # meets the black pixel (2, 3) after half a cell; along -u it runs 2.5 cells to the map's
    # edge; along +v (up the picture) it meets nothing until the top edge, 2.5 cells away.
    start = picture_cell_to_world(2, 2, 0.5, 0.5, yaw)
    ranges = w.cast_rays(start, [yaw, yaw + math.pi, yaw + math.pi / 2], 100.0)
    np.testing.assert_allclose(ranges, [0.5 * YAW_RES, 2.5 * YAW_RES, 2.5 * YAW_RES], atol=1e-9)


def test_quarter_turn_tolerance_and_grid_turns() -> None:
    assert maps.quarter_turns(math.pi / 2 + 5e-10) == 1
    assert maps.quarter_turns(math.pi / 2 + 1e-8) is None
    assert maps.quarter_turns(-math.pi) == 2 and maps.quarter_turns(5 * math.pi / 2) == 1
    # Row 0 (the bottom) blocked at columns 0 and 1; resolution 2, so the map is 6 m x 4 m.
    # Cell (0, 0) has its centre at map (1, 1), cell (0, 1) at map (3, 1).
    b = np.array([[True, True, False], [False, False, False]])
    # k = 1: world = (10 - v, 20 + u), corner (10 - 4, 20): centres (9, 21) and (9, 23).
    g, corner = maps.turn_grid(b, 2.0, (10.0, 20.0), 1)
    assert corner == (6.0, 20.0) and g.tolist() == [[False, True], [False, True], [False, False]]
    # k = 2: world = (10 - u, 20 - v), corner (4, 16): centres (9, 19) and (7, 19).
    g, corner = maps.turn_grid(b, 2.0, (10.0, 20.0), 2)
    assert corner == (4.0, 16.0) and g.tolist() == [[False, False, False], [False, True, True]]
    # k = 3: world = (10 + v, 20 - u), corner (10, 14): centres (11, 19) and (11, 17).
    g, corner = maps.turn_grid(b, 2.0, (10.0, 20.0), 3)
    assert corner == (10.0, 14.0) and g.tolist() == [[False, False], [True, False], [True, False]]
    g, corner = maps.turn_grid(b, 2.0, (10.0, 20.0), 0)
    assert corner == (10.0, 20.0) and g.tolist() == b.tolist()


def test_map_world_round_trip() -> None:
    rng = np.random.default_rng(7)
    pts = rng.uniform(-50, 50, (100, 2))
    for yaw in (0.0, 0.3, -1.0, 3.14):
        origin = (3.0, -4.0, yaw)
        back = maps.world_to_map(maps.map_to_world(pts, origin), origin)
        np.testing.assert_allclose(back, pts, atol=1e-12)


# ---- the real maps ---------------------------------------------------------------------------


def raw_png_rgb(path: Path) -> np.ndarray:
    """Pixels of a non-interlaced 8-bit RGB PNG, rows top to bottom: our own inflate + unfilter."""
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    pos, idat, ihdr = 8, b"", b""
    while pos < len(data):
        (n,) = struct.unpack(">I", data[pos : pos + 4])
        kind, body = data[pos + 4 : pos + 8], data[pos + 8 : pos + 8 + n]
        if kind == b"IHDR":
            ihdr = body
        elif kind == b"IDAT":
            idat += body
        pos += 12 + n
    w, h, depth, colour, _, _, interlace = struct.unpack(">IIBBBBB", ihdr)
    assert (depth, colour, interlace) == (8, 2, 0)
    raw = zlib.decompress(idat)
    bpp, stride = 3, 3 * w
    out = np.zeros((h, stride), np.int64)
    prev = np.zeros(stride, np.int64)
    for y in range(h):
        f = raw[y * (stride + 1)]
        line = np.frombuffer(raw, np.uint8, stride, y * (stride + 1) + 1).astype(np.int64)
        cur = np.zeros(stride, np.int64)
        for i in range(stride):
            a = cur[i - bpp] if i >= bpp else 0
            b = prev[i]
            c = prev[i - bpp] if i >= bpp else 0
            if f == 0:
                pred = 0
            elif f == 1:
                pred = a
            elif f == 2:
                pred = b
            elif f == 3:
                pred = (a + b) // 2
            else:
                pa, pb, pc = abs(b - c), abs(a - c), abs(a + b - 2 * c)
                pred = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
            cur[i] = (line[i] + pred) % 256
        out[y] = cur
        prev = cur
    return out.reshape(h, w, 3)


def raw_shade(image: Path) -> np.ndarray:
    """Shade in [0, 1] of every pixel, rows top to bottom, from the raw bytes."""
    if image.suffix == ".png":
        return raw_png_rgb(image).mean(axis=-1) / 255.0
    return raw_p5(image).astype(float) / 255.0


@pytest.mark.parametrize("yaml_path", ROSMAPS, ids=lambda p: p.stem)
def test_every_shipped_ros_map_loads_as_its_yaml_says(yaml_path: Path) -> None:
    meta = yaml.safe_load(yaml_path.read_text())
    shade = raw_shade(yaml_path.parent / meta["image"])
    h, w = shade.shape
    p = 1.0 - shade
    occupied = p > meta["occupied_thresh"]
    free = p < meta["free_thresh"]
    world = aahp.World.from_ros_map(yaml_path)
    res = float(meta["resolution"])
    assert world.grid is not None and world.grid.resolution == res
    assert world.grid.shape == (h, w)
    assert world.size == pytest.approx((w * res, h * res), rel=1e-12)
    assert world.origin == tuple(float(v) for v in meta["origin"][:2])
    # Every cell as the raw bytes say (unknown counts as blocked), the picture's top row last.
    np.testing.assert_array_equal(world.grid.occupied, ~free[::-1])
    np.testing.assert_array_equal(
        aahp.World.from_ros_map(yaml_path, unknown="free").grid.occupied, occupied[::-1]
    )
    # Plausible building maps: mostly free or unknown space, and walls.
    fractions = (free.mean(), occupied.mean())
    assert 0.05 < fractions[0] < 0.99 and 0.001 < fractions[1] < 0.5, fractions
    # A few cells through the world's geometry: centres of free cells have clearance > 0.
    rng = np.random.default_rng(11)
    ys, xs = rng.integers(0, h, 40), rng.integers(0, w, 40)
    x0, y0 = world.origin
    centres = np.stack([x0 + (xs + 0.5) * res, y0 + (h - 1 - ys + 0.5) * res], axis=1)
    np.testing.assert_array_equal(world.clearance(centres) > 0.0, free[ys, xs])


@pytest.mark.parametrize("yaw", [3.14, -1.0])
def test_a_real_map_at_any_yaw(tmp_path: Path, yaw: float) -> None:
    src = SHIPPED_ROSMAPS / "tb3_sandbox.yaml"
    meta = yaml.safe_load(src.read_text())
    meta["image"] = str((SHIPPED_ROSMAPS / meta["image"]).resolve())
    meta["origin"] = [meta["origin"][0], meta["origin"][1], yaw]
    y = tmp_path / "turned.yaml"
    y.write_text(yaml.safe_dump(meta))
    shade = raw_shade(Path(meta["image"]))
    free = 1.0 - shade < meta["free_thresh"]
    h, w = shade.shape
    world = aahp.World.from_ros_map(y)
    assert world.grid is None
    rng = np.random.default_rng(5)
    ys, xs = rng.integers(0, h, 300), rng.integers(0, w, 300)
    res, (x0, y0) = float(meta["resolution"]), meta["origin"][:2]
    u, v = (xs + 0.5) * res, (h - 1 - ys + 0.5) * res
    pts = np.stack(
        [x0 + math.cos(yaw) * u - math.sin(yaw) * v, y0 + math.sin(yaw) * u + math.cos(yaw) * v],
        axis=1,
    )
    np.testing.assert_array_equal(world.clearance(pts) > 0.0, free[ys, xs])
    # Points of the bounding box outside the rotated map are blocked; the outside is cut into
    # strips, so sample densely.
    x0w, y0w, x1w, y1w = world.bounds
    q = rng.uniform((x0w, y0w), (x1w, y1w), (40000, 2))
    dx, dy = q[:, 0] - x0, q[:, 1] - y0
    mu = math.cos(yaw) * dx + math.sin(yaw) * dy
    mv = -math.sin(yaw) * dx + math.cos(yaw) * dy
    outside = (mu < -1e-9) | (mu > w * res + 1e-9) | (mv < -1e-9) | (mv > h * res + 1e-9)
    assert outside.sum() > 50  # about 130 at yaw 3.14, where the corners are slivers
    assert np.all(world.clearance(q[outside]) == 0.0)


# ---- the walk-through in docs/maps.md runs as written ------------------------------------------


def test_docs_walkthrough_from_yaml_to_a_plotted_run(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    pytest.importorskip("matplotlib")
    doc = (Path(__file__).parents[1] / "docs" / "maps.md").read_text()
    section = doc.split("## A ROS map, from YAML to a plotted AAHP run", 1)[1]
    code = section.split("```python\n", 1)[1].split("```", 1)[0]
    # Run it from an empty directory: the maps come with the package.
    (tmp_path / "repo").mkdir()
    monkeypatch.chdir(tmp_path / "repo")
    namespace: dict[str, object] = {}
    exec(compile(code, "docs/maps.md", "exec"), namespace)
    res = namespace["res"]
    assert isinstance(res, aahp.Result) and res.outcome == "reached"
    png = tmp_path / "repo" / "depot_aahp.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 10_000
