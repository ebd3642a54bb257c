"""Readers for the map files users already have: ROS ``map_server`` / Nav2 YAML + PGM/PNG,
MovingAI ``.map`` grids, plain occupancy images.

Every reader returns NumPy arrays; :class:`aahp.World` builds worlds from them
(:meth:`~aahp.World.from_ros_map`, :meth:`~aahp.World.from_movingai`,
:meth:`~aahp.World.from_image`). Every malformed input raises :class:`aahp.MapFormatError` with a
message that starts with the offending file's path. The rules are listed in ``docs/maps.md``.

Occupancy arrays follow ROS ``nav_msgs/OccupancyGrid``: ``int8`` with ``-1`` unknown, ``0`` free,
``100`` occupied (``scale`` mode adds 1-99), row 0 at the bottom of the map.

>>> import aahp.maps, pathlib, tempfile
>>> d = pathlib.Path(tempfile.mkdtemp())
>>> _ = (d / "m.pgm").write_bytes(b"P2\\n# tiny\\n3 1\\n255\\n0 205 254\\n")
>>> _ = (d / "m.yaml").write_text(
...     "image: m.pgm\\nresolution: 0.5\\norigin: [0, 0, 0]\\nnegate: 0\\n"
...     "occupied_thresh: 0.65\\nfree_thresh: 0.196\\n")
>>> m = aahp.maps.read_ros_map(d / "m.yaml")
>>> m.occupancy.tolist(), m.resolution, m.origin
([[100, -1, 0]], 0.5, (0.0, 0.0, 0.0))
"""

from __future__ import annotations

import math
import numbers
import os
import re
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np
import numpy.typing as npt
import yaml  # type: ignore[import-untyped]

from aahp._aahp import GRID_MAX_CELLS, MapFormatError, UnknownMethodError

__all__ = [
    "RosMap",
    "map_to_world",
    "occupancy_to_blocked",
    "pixel_limit",
    "quarter_turns",
    "read_movingai",
    "read_occupancy_image",
    "read_pgm",
    "read_ros_map",
    "rotated_obstacles",
    "turn_grid",
    "world_to_map",
]

Int8Array = npt.NDArray[np.int8]

ROS_REQUIRED = ("image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh")
ROS_OPTIONAL = ("mode",)
ROS_MODES = ("trinary", "scale", "raw")

MAX_CELLS: int = GRID_MAX_CELLS
"""The grid limit of the core (2**28 cells); no map may have more cells."""
MAX_YAML_BYTES = 1 << 20
"""A map YAML file longer than this (1 MiB; real ones are a few hundred bytes) is refused."""


class RosMap(NamedTuple):
    """A ROS map: ``occupancy`` int8 (rows, cols) with row 0 at the bottom, ``resolution``
    (m/cell) and ``origin`` ``(x, y, yaw)`` of the lower-left corner of cell (0, 0)."""

    occupancy: Int8Array
    resolution: float
    origin: tuple[float, float, float]


def _fail(path: str | os.PathLike[str], problem: str) -> MapFormatError:
    return MapFormatError(f"{os.fspath(path)}: {problem}")


def _read_bytes(path: str | os.PathLike[str], what: str, limit: int | None = None) -> bytes:
    """The file's bytes; a missing or unreadable file, or one longer than ``limit`` bytes
    (checked before reading), is a MapFormatError naming it."""
    try:
        p = Path(path)
        if limit is not None and p.stat().st_size > limit:
            raise _fail(path, f"{what} too large: {p.stat().st_size} bytes, the limit is {limit}")
        return p.read_bytes()
    except FileNotFoundError:
        raise _fail(path, f"{what} not found") from None
    except IsADirectoryError:
        raise _fail(path, f"{what} is a directory") from None
    except OSError as e:
        raise _fail(path, f"cannot read {what}: {e}") from None


# ---- images (decoded by Pillow) ---------------------------------------------------------------


def pixel_limit() -> int:
    """The most pixels a map image may have:
    ``min(aahp.grid.MAX_CELLS, PIL.Image.MAX_IMAGE_PIXELS)``.

    With Pillow's default decompression-bomb limit that is 89,478,485 pixels (for example
    9459 x 9459, a 473 m square at 5 cm). Raise ``PIL.Image.MAX_IMAGE_PIXELS`` (or set it to
    ``None``) to load bigger maps, up to :data:`aahp.grid.MAX_CELLS` (2**28). The size is checked
    from the image header, before any pixel is decoded.

    >>> pixel_limit() <= 2**28
    True
    """
    from PIL import Image

    pil = Image.MAX_IMAGE_PIXELS
    return MAX_CELLS if pil is None else min(MAX_CELLS, int(pil))


class _Levels(NamedTuple):
    """Decoded pixels: ``levels`` (h, w) integers in ``0..top``, rows in file order; the shade
    of a pixel is ``(level / channels) / (top / channels)``; ``opaque`` is None when the image
    has no alpha channel."""

    levels: npt.NDArray[np.integer[Any]]
    channels: int
    top: int
    opaque: npt.NDArray[np.bool_] | None


_NETPBM_WHITESPACE = np.frombuffer(b" \t\n\r\x0b\x0c", dtype=np.uint8)


def _decode(path: str | os.PathLike[str], alpha_in_shade: bool) -> _Levels:
    """Open an image with Pillow, check its size from the header, decode it, check it.

    Every failure is a MapFormatError starting with ``path``.
    """
    from PIL import Image, UnidentifiedImageError

    p = Path(path)
    if not p.is_file():
        raise _fail(path, "image file not found" if not p.exists() else "not a regular file")
    try:
        img = Image.open(p)
    except (Image.DecompressionBombError, Image.DecompressionBombWarning) as e:
        raise _fail(
            path, f"image too large ({e}); the limit is {pixel_limit()} (aahp.maps.pixel_limit())"
        ) from None
    except UnidentifiedImageError:
        raise _fail(path, "not an image Pillow can read (unknown or broken header)") from None
    except Exception as e:  # Pillow raises OSError, ValueError, SyntaxError, ... on bad headers
        raise _fail(path, f"bad image header: {e}") from None
    with img:
        width, height = img.size
        if width < 1 or height < 1:
            raise _fail(path, f"bad image size {width} x {height}")
        if width * height > pixel_limit():
            raise _fail(
                path,
                f"image too large: {width} x {height} = {width * height} pixels, the limit is "
                f"{pixel_limit()} (aahp.maps.pixel_limit())",
            )
        netpbm = img.format == "PPM"
        is_pgm = netpbm and img.get_format_mimetype() == "image/x-portable-graymap"
        if p.suffix.lower() == ".pgm" and not is_pgm:
            raise _fail(
                path, f"named .pgm but not a PGM (P2/P5) file: Pillow reads it as {img.format}"
            )
        # Pillow's own header parse: where the samples start and how they are coded.
        tile = img.tile[0] if netpbm and len(img.tile) == 1 else None
        try:
            img.load()
        except Exception as e:  # truncated data, bad samples, decoder errors
            raise _fail(path, f"cannot decode image: {e}") from None
        if tile is not None and img.mode != "1":
            _check_netpbm_samples(path, tile, width, height, len(img.getbands()))
        return _levels(path, img, alpha_in_shade)


def _check_netpbm_samples(
    path: str | os.PathLike[str], tile: Any, width: int, height: int, bands: int
) -> None:
    """Checks Pillow does not make on P2/P3/P5/P6 data (it ignores data past the last sample
    and, for a binary file whose maxval is not 255 or 65535, clamps samples above maxval)."""
    codec, offset, args = tile[0], int(tile[2]), tile[3]
    maxval = int(args[-1]) if isinstance(args, tuple) else (65535 if "16" in str(args) else 255)
    count = width * height * bands
    data = Path(path).read_bytes()[offset:]
    if codec == "ppm_plain":
        v = np.frombuffer(re.sub(rb"#[^\r\n]*", b"", data), dtype=np.uint8)
        space = np.isin(v, _NETPBM_WHITESPACE)
        tokens = int(np.count_nonzero(~space[1:] & space[:-1])) + int(v.size > 0 and not space[0])
        if tokens != count:
            raise _fail(path, f"size mismatch: {tokens} values for {width} x {height} pixels")
        return
    need = count * (1 if maxval < 256 else 2)
    rest = data[need:]
    if rest.strip(bytes(_NETPBM_WHITESPACE)):
        raise _fail(
            path, f"size mismatch: {len(rest)} bytes after the {width} x {height} pixel data"
        )
    if maxval not in (255, 65535):
        raw = np.frombuffer(data[:need], dtype=np.uint8 if maxval < 256 else np.dtype(">u2"))
        if raw.size and int(raw.max()) > maxval:
            raise _fail(path, f"pixel value {int(raw.max())} exceeds maxval {maxval}")


def _levels(path: str | os.PathLike[str], img: Any, alpha_in_shade: bool) -> _Levels:
    """Integer levels of a decoded Pillow image (see :class:`_Levels`)."""
    mode = img.mode
    if mode in ("I", "I;16", "I;16B", "I;16L", "I;16N"):
        v = np.asarray(img)
        lo, hi = int(v.min()), int(v.max())
        if lo < 0 or hi > 65535:
            raise _fail(path, f"{mode} image has values {lo}..{hi}, outside 0..65535")
        return _Levels(v.astype(np.uint16), 1, 65535, None)
    if mode == "L":
        return _Levels(np.asarray(img), 1, 255, None)
    if mode == "1":
        return _Levels(np.asarray(img.convert("L")), 1, 255, None)
    if mode == "F":
        raise _fail(path, "floating-point images (mode F) are not occupancy images")
    has_alpha = mode in ("LA", "La", "PA", "RGBA", "RGBa") or (
        mode == "P" and "transparency" in img.info
    )
    try:
        rgba = np.asarray(img.convert("RGBA"))
    except Exception as e:
        raise _fail(path, f"cannot convert a mode {mode} image to RGBA: {e}") from None
    sums = rgba[..., :3].sum(axis=-1, dtype=np.uint16)
    opaque = rgba[..., 3] == 255 if has_alpha else None
    if alpha_in_shade and has_alpha:
        return _Levels(sums + rgba[..., 3], 4, 4 * 255, opaque)
    return _Levels(sums, 3, 3 * 255, opaque)


def read_pgm(path: str | os.PathLike[str]) -> tuple[npt.NDArray[np.uint16], int]:
    """Read a PGM image (``P2`` plain or ``P5`` binary) with Pillow: ``(samples (h, w), top)``.

    Rows are in file order (row 0 = top of the picture); the shade of a pixel is
    ``sample / top``. ``top`` is 255 for 8-bit files and 65535 for 16-bit ones (maxval > 255);
    Pillow rescales a file's maxval to that range (``round(v / maxval * top)``).

    >>> import tempfile, pathlib
    >>> f = pathlib.Path(tempfile.mkdtemp()) / "a.pgm"
    >>> _ = f.write_bytes(b"P2 3 1 1000 0 500 1000")
    >>> v, top = read_pgm(f)
    >>> v.tolist(), top
    ([[0, 32768, 65535]], 65535)
    """
    if Path(path).suffix.lower() != ".pgm":
        try:
            with open(path, "rb") as f:
                head = f.read(2)
        except OSError as e:
            raise _fail(path, f"cannot read image file: {e}") from None
        if head not in (b"P2", b"P5"):
            raise _fail(path, f"not a PGM file: magic {head!r}, expected b'P2' or b'P5'")
    lv = _decode(path, alpha_in_shade=False)
    return lv.levels.astype(np.uint16), lv.top


def _classify(
    shade: npt.NDArray[np.float64],
    *,
    negate: bool,
    occupied_thresh: float,
    free_thresh: float,
    mode: str,
) -> Int8Array:
    """ROS map_server classification of shades into occupancy values (transparency aside)."""
    out = np.full(shade.shape, -1, dtype=np.int8)
    if mode == "raw":
        v = np.round(shade * 255.0)
        ok = (v >= 0) & (v <= 100)
        out[ok] = v[ok].astype(np.int8)
        return out
    occ = shade if negate else 1.0 - shade
    occupied = occ > occupied_thresh
    free = occ < free_thresh
    out[occupied] = 100
    out[free] = 0
    if mode == "scale":
        mid = ~occupied & ~free
        ratio = (occ[mid] - free_thresh) / (occupied_thresh - free_thresh)
        out[mid] = np.rint(ratio * 100.0).astype(np.int8)
    return out


def read_occupancy_image(
    path: str | os.PathLike[str],
    *,
    negate: bool = False,
    occupied_thresh: float = 0.65,
    free_thresh: float = 0.196,
    mode: str = "trinary",
) -> Int8Array:
    """Classify an image into ROS occupancy values, row 0 at the bottom (image row ``y`` is row
    ``h - 1 - y``). The image is decoded by Pillow (8- and 16-bit PGM P2/P5, PNG grey, grey +
    alpha, RGB, RGBA, palette, and anything else Pillow reads); a pixel's shade ``s`` is the
    mean of its colour channels over 255 (16-bit grey: over 65535), and ``p = 1 - s`` (``s``
    with ``negate``); see :func:`read_ros_map` for the modes and ``docs/maps.md`` for the rules.

    >>> import tempfile, pathlib
    >>> f = pathlib.Path(tempfile.mkdtemp()) / "two.pgm"
    >>> _ = f.write_bytes(b"P2 1 2 255 0 255")
    >>> read_occupancy_image(f).tolist()
    [[0], [100]]
    """
    _check_thresholds(path, occupied_thresh, free_thresh)
    if mode not in ROS_MODES:
        raise UnknownMethodError(f"mode must be one of {ROS_MODES}, got {mode!r}")
    lv = _decode(path, alpha_in_shade=mode == "trinary")
    # Classify each possible level once (at most 65536 of them), then look the pixels up.
    shade = (np.arange(lv.top + 1, dtype=np.float64) / lv.channels) / (lv.top / lv.channels)
    table = _classify(
        shade,
        negate=bool(negate),
        occupied_thresh=float(occupied_thresh),
        free_thresh=float(free_thresh),
        mode=mode,
    )
    occ = table[lv.levels]
    if mode == "scale" and lv.opaque is not None:
        occ[~lv.opaque] = -1
    return np.ascontiguousarray(occ[::-1])


def _check_thresholds(path: str | os.PathLike[str], occupied: Any, free: Any) -> None:
    for name, v in (("occupied_thresh", occupied), ("free_thresh", free)):
        if not _is_real(v) or not 0.0 <= float(v) <= 1.0:
            raise _fail(path, f"{name} must be a number in [0, 1], got {v!r}")
    if not float(free) < float(occupied):
        raise _fail(path, f"free_thresh ({free}) must be < occupied_thresh ({occupied})")


def _is_real(v: Any) -> bool:
    return (
        isinstance(v, numbers.Real)
        and not isinstance(v, bool)
        and math.isfinite(float(v))
    )


# ---- ROS map_server YAML ------------------------------------------------------------------------


def read_ros_map(yaml_path: str | os.PathLike[str]) -> RosMap:
    """Read a ROS ``map_server`` / Nav2 map: the YAML file and the image it names.

    YAML fields (parsed with ``yaml.safe_load``): ``image`` (path, relative to the YAML file's
    directory unless absolute), ``resolution`` (> 0), ``origin`` (exactly 3 numbers
    ``[x, y, yaw]``), ``negate`` (0/1 or a bool), ``occupied_thresh`` and ``free_thresh`` (in
    ``[0, 1]``, ``free < occupied``) are required; ``mode`` (``trinary`` | ``scale`` | ``raw``,
    default ``trinary``) is optional; any other field is an error. The origin's yaw may be any
    angle: it is returned as read (:meth:`aahp.World.from_ros_map` rotates the frame). An image
    path that does not exist is an error naming the YAML file and the path tried.

    With ``s`` the pixel shade in ``[0, 1]`` (``v / 255`` for 8-bit images) and
    ``p = 1 - s`` (``s`` when ``negate``): ``trinary`` gives 100 if ``p > occupied_thresh``, 0 if
    ``p < free_thresh``, else -1; ``scale`` does the same but maps the band in between to
    ``rint(100 (p - free) / (occupied - free))`` and makes non-opaque pixels -1; ``raw`` stores
    ``round(255 s)`` when it is in 0..100 and -1 otherwise (``negate`` ignored, as in Nav2).
    """
    raw = _read_bytes(yaml_path, "map YAML file", MAX_YAML_BYTES)
    try:
        doc = yaml.safe_load(raw)
    except yaml.YAMLError as e:
        raise _fail(yaml_path, f"invalid YAML: {e}") from None
    if not isinstance(doc, dict):
        raise _fail(yaml_path, f"expected a mapping of map fields, got {type(doc).__name__}")
    missing = [k for k in ROS_REQUIRED if k not in doc]
    if missing:
        raise _fail(yaml_path, f"missing field(s): {', '.join(missing)}")
    extra = sorted(str(k) for k in doc if k not in ROS_REQUIRED + ROS_OPTIONAL)
    if extra:
        raise _fail(yaml_path, f"unknown field(s): {', '.join(extra)}")
    image = doc["image"]
    if not isinstance(image, str) or not image:
        raise _fail(yaml_path, f"image must be a non-empty file name, got {image!r}")
    res = doc["resolution"]
    if not _is_real(res) or not float(res) > 0.0:
        raise _fail(yaml_path, f"resolution must be a number > 0, got {res!r}")
    origin = doc["origin"]
    if not isinstance(origin, list) or len(origin) != 3 or not all(map(_is_real, origin)):
        raise _fail(yaml_path, f"origin must be a list of 3 numbers [x, y, yaw], got {origin!r}")
    negate = doc["negate"]
    if negate not in (0, 1) or (not isinstance(negate, (bool, int))):
        raise _fail(yaml_path, f"negate must be 0, 1, true or false, got {negate!r}")
    _check_thresholds(yaml_path, doc["occupied_thresh"], doc["free_thresh"])
    mode = doc.get("mode", "trinary")
    if mode not in ROS_MODES:
        raise _fail(yaml_path, f"mode must be one of {', '.join(ROS_MODES)}, got {mode!r}")
    image_path = Path(image)
    if not image_path.is_absolute():
        image_path = Path(yaml_path).parent / image_path
    if not image_path.is_file():
        problem = "does not exist" if not image_path.exists() else "is not a regular file"
        raise _fail(
            yaml_path,
            f"image file {os.fspath(image_path)} {problem} (image: {image!r}; a relative path is "
            "taken from the YAML file's directory)",
        )
    try:
        occ = read_occupancy_image(
            image_path,
            negate=bool(negate),
            occupied_thresh=float(doc["occupied_thresh"]),
            free_thresh=float(doc["free_thresh"]),
            mode=mode,
        )
    except MapFormatError as e:
        raise MapFormatError(f"{e} (the image of map {os.fspath(yaml_path)})") from None
    ox, oy, yaw = (float(v) for v in origin)
    return RosMap(occ, float(res), (ox, oy, yaw))


def occupancy_to_blocked(
    occupancy: Any, unknown: str = "occupied", lethal: int = 100
) -> npt.NDArray[np.bool_]:
    """Obstacle cells of an occupancy array: ``value >= lethal``, plus unknown (-1) cells when
    ``unknown="occupied"`` (the safe default for planning; ``"free"`` makes them free).

    >>> occupancy_to_blocked(np.array([[-1, 0, 50, 100]], np.int8)).tolist()
    [[True, False, False, True]]
    """
    if unknown not in ("occupied", "free"):
        raise UnknownMethodError(f"unknown must be 'occupied' or 'free', got {unknown!r}")
    occ = np.asarray(occupancy)
    if occ.dtype.kind not in "iu":
        raise MapFormatError(f"occupancy must be an integer array, got dtype {occ.dtype}")
    blocked = occ >= int(lethal)
    if unknown == "occupied":
        blocked |= occ < 0
    return np.ascontiguousarray(blocked)


# ---- the map frame -----------------------------------------------------------------------------

QUARTER_TURN_TOL = 1e-9
"""A yaw within this many radians of a multiple of pi/2 is treated as exactly that multiple."""


def map_to_world(points: Any, origin: tuple[float, float, float]) -> npt.NDArray[np.float64]:
    """Map-frame points ``(u, v)`` in metres -> world ``(x, y)``: ``(x0, y0) + R(yaw) (u, v)``.

    This is map_server's convention: ``origin = (x0, y0, yaw)`` is the world pose of the
    lower-left corner of cell (0, 0); cell ``(row, col)`` covers map-frame
    ``[col, col + 1] x [row, row + 1]`` times the resolution. ``(n, 2) -> (n, 2)``.

    >>> map_to_world([(1.0, 0.0)], (2.0, 3.0, math.pi / 2)).round(12).tolist()
    [[2.0, 4.0]]
    """
    p = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    x0, y0, yaw = (float(v) for v in origin)
    c, s = math.cos(yaw), math.sin(yaw)
    return np.stack([x0 + c * p[:, 0] - s * p[:, 1], y0 + s * p[:, 0] + c * p[:, 1]], axis=1)


def world_to_map(points: Any, origin: tuple[float, float, float]) -> npt.NDArray[np.float64]:
    """The inverse of :func:`map_to_world`: world ``(x, y)`` -> map-frame ``(u, v)`` metres.

    >>> world_to_map([(2.0, 4.0)], (2.0, 3.0, math.pi / 2)).round(12).tolist()
    [[1.0, 0.0]]
    """
    p = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    x0, y0, yaw = (float(v) for v in origin)
    c, s = math.cos(yaw), math.sin(yaw)
    dx, dy = p[:, 0] - x0, p[:, 1] - y0
    return np.stack([c * dx + s * dy, -s * dx + c * dy], axis=1)


def quarter_turns(yaw: float) -> int | None:
    """``k`` in 0..3 when ``yaw`` is within :data:`QUARTER_TURN_TOL` of ``k pi/2`` (mod 2 pi),
    else None.

    >>> quarter_turns(0.0), quarter_turns(-math.pi / 2), quarter_turns(math.pi), quarter_turns(3.14)
    (0, 3, 2, None)
    """
    k = round(yaw / (math.pi / 2))
    if abs(yaw - k * (math.pi / 2)) <= QUARTER_TURN_TOL:
        return int(k) % 4
    return None


def turn_grid(
    blocked: Any, resolution: float, origin: tuple[float, float], k: int
) -> tuple[npt.NDArray[np.bool_], tuple[float, float]]:
    """A map-frame grid (row 0 at the bottom) turned by ``k`` quarter turns counter-clockwise
    about ``origin``: the world-frame grid and the world position of its lower-left corner.

    The grid is only transposed and flipped (exact); the corner is ``origin`` shifted by the
    map's width ``W`` and height ``H``: ``k = 1``: ``(x0 - H, y0)``, ``k = 2``:
    ``(x0 - W, y0 - H)``, ``k = 3``: ``(x0, y0 - W)``.

    >>> g = np.array([[True, False, False]])  # one row, three columns, blocked at col 0
    >>> t, corner = turn_grid(g, 1.0, (0.0, 0.0), 1)
    >>> t.astype(int).tolist(), corner
    ([[1], [0], [0]], (-1.0, 0.0))
    """
    b = np.asarray(blocked, dtype=np.bool_)
    rows, cols = b.shape
    x0, y0 = float(origin[0]), float(origin[1])
    w, h = cols * float(resolution), rows * float(resolution)
    k %= 4
    if k == 0:
        return np.ascontiguousarray(b), (x0, y0)
    if k == 1:  # world (x, y) = (x0 - v, y0 + u): world row = col, world col = rows - 1 - row
        return np.ascontiguousarray(b.T[:, ::-1]), (x0 - h, y0)
    if k == 2:  # (x0 - u, y0 - v)
        return np.ascontiguousarray(b[::-1, ::-1]), (x0 - w, y0 - h)
    return np.ascontiguousarray(b.T[::-1, :]), (x0, y0 - w)  # (x0 + v, y0 - u)


PIECE_CELLS = 16
"""Side, in cells, of the largest piece a rotated map's obstacles are cut into (see
:func:`rotated_obstacles`): a rotated piece's bounding box is what the BVH tests rays against,
and long rotated pieces have big, mostly empty boxes. 16 was the fastest of 8, 16, 32, 64 and
uncut in scans of the shared ROS maps at yaw 0.3 (``docs/maps.md``)."""


def rotated_obstacles(
    blocked: Any, resolution: float, origin: tuple[float, float, float]
) -> tuple[tuple[float, float], tuple[float, float], list[tuple[str, list[float]]]]:
    """A map at any yaw as exact world geometry: ``(size, corner, obstacles)`` for
    :class:`aahp.World`.

    The blocked cells are merged into rectangles by the core (the same merge as
    :meth:`aahp.World.from_grid`), cut into pieces of at most :data:`PIECE_CELLS` cells a side,
    and each piece is rotated into a 4-point polygon. The world is the map's axis-aligned
    bounding box; its four corners outside the rotated map are right triangles, blocked (outside
    the map is obstacle, like the border of any world), cut into strips about
    :data:`PIECE_CELLS` cells wide. Every polygon vertex is computed from its integer grid vertex
    by one formula, so pieces that share a grid vertex share it bit for bit. ``obstacles`` is in
    the ``(kind, flat coordinates)`` form of :class:`aahp._aahp.WorldCore`.

    >>> size, corner, obs = rotated_obstacles(np.zeros((1, 1), bool), 1.0, (0.0, 0.0, math.pi / 4))
    >>> [round(v, 12) for v in size], len(obs)
    ([1.414213562373, 1.414213562373], 4)
    """
    from aahp import _aahp

    b = np.ascontiguousarray(blocked, dtype=np.bool_)
    rows, cols = b.shape
    res = float(resolution)

    def vertices(i: npt.NDArray[np.float64], j: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
        return map_to_world(np.stack([i * res, j * res], axis=-1).reshape(-1, 2), origin)

    corners = vertices(np.array([0.0, cols, cols, 0.0]), np.array([0.0, 0.0, rows, rows]))
    lo, hi = corners.min(axis=0), corners.max(axis=0)
    obstacles: list[tuple[str, list[float]]] = []
    if b.any():
        # Merged rectangles in cell units (integers, exact), from the core, then cut.
        merged = [d for _, d in _aahp.WorldCore.from_grid(b, 1.0, (0.0, 0.0)).obstacles()]
        pieces = [
            (x, y, min(x + PIECE_CELLS, x1), min(y + PIECE_CELLS, y1))
            for x0, y0, x1, y1 in merged
            for x in np.arange(x0, x1, PIECE_CELLS).tolist()
            for y in np.arange(y0, y1, PIECE_CELLS).tolist()
        ]
        r = np.array(pieces, dtype=np.float64)
        quads = vertices(r[:, [0, 2, 2, 0]], r[:, [1, 1, 3, 3]]).reshape(-1, 8)
        obstacles = [("polygon", q) for q in quads.tolist()]
    for a in range(4):
        pa, pb = corners[a], corners[(a + 1) % 4]
        for cand in ((pb[0], pa[1]), (pa[0], pb[1])):
            corner = np.array(cand)
            e, f = pb - pa, corner - pa
            if e[0] * f[1] - e[1] * f[0] < 0.0:  # right of the counter-clockwise edge: outside
                obstacles += _corner_strips(pa, corner, pb, res)
                break
    size = (float(hi[0] - lo[0]), float(hi[1] - lo[1]))
    return size, (float(lo[0]), float(lo[1])), obstacles


def _corner_strips(
    pa: npt.NDArray[np.float64],
    corner: npt.NDArray[np.float64],
    pb: npt.NDArray[np.float64],
    res: float,
) -> list[tuple[str, list[float]]]:
    """The right triangle ``pa, corner, pb`` (legs along the axes, ``pa -> pb`` the map's edge)
    cut by lines parallel to the leg ``corner -> pb`` into ``n`` strips: a triangle, then
    trapezoids between ``H_k = pa + k/n (pb - pa)`` on the edge and ``Q_k = pa + k/n
    (corner - pa)`` on the other leg."""
    leg = float(np.abs(corner - pa).max())
    n = max(1, math.ceil(leg / (PIECE_CELLS * res)))
    t = np.arange(n + 1)[:, None] / n
    h = pa + t * (pb - pa)
    q = pa + t * (corner - pa)
    h[n], q[n] = pb, corner
    out = [("polygon", [*pa.tolist(), *h[1].tolist(), *q[1].tolist()])]
    for k in range(1, n):
        strip = [*h[k].tolist(), *h[k + 1].tolist(), *q[k + 1].tolist(), *q[k].tolist()]
        out.append(("polygon", strip))
    return out


# ---- MovingAI -----------------------------------------------------------------------------------


def read_movingai(path: str | os.PathLike[str]) -> npt.NDArray[np.bool_]:
    """Read a MovingAI ``.map``: bool (height, width), True = blocked, row ``y`` = file row ``y``.

    The header is ``type octile``, ``height H``, ``width W`` (either order), ``map``; then H rows
    of exactly W characters. ``.``, ``G`` and ``S`` are passable, every other character is
    blocked. LF and CRLF line ends are accepted; blank lines after the grid are ignored.
    """
    # A map of MAX_CELLS cells has at most MAX_CELLS characters plus 2 line-end bytes a row.
    raw = _read_bytes(path, "map file", 3 * MAX_CELLS + 4096)
    try:
        text = raw.decode("ascii")
    except UnicodeDecodeError as e:
        raise _fail(path, f"not an ASCII MovingAI map: {e}") from None
    lines = [line[:-1] if line.endswith("\r") else line for line in text.split("\n")]
    header = [line.split() for line in lines[:4]]
    if len(header) < 4:
        raise _fail(path, "truncated header: expected 'type', 'height', 'width' and 'map' lines")
    if header[0] != ["type", "octile"]:
        raise _fail(path, f"bad header line 1: expected 'type octile', got {lines[0]!r}")
    dims: dict[str, int] = {}
    for i in (1, 2):
        h = header[i]
        if len(h) != 2 or h[0] not in ("height", "width") or h[0] in dims or not h[1].isdigit():
            raise _fail(
                path, f"bad header line {i + 1}: expected 'height H' / 'width W', got {lines[i]!r}"
            )
        dims[h[0]] = int(h[1])
    if header[3] != ["map"]:
        raise _fail(path, f"bad header line 4: expected 'map', got {lines[3]!r}")
    height, width = dims["height"], dims["width"]
    if height < 1 or width < 1:
        raise _fail(path, f"bad size {width} x {height}")
    if height * width > MAX_CELLS:
        raise _fail(path, f"map too large: {width} x {height} cells, the limit is {MAX_CELLS}")
    rows = lines[4 : 4 + height]
    if len(rows) < height:
        raise _fail(path, f"truncated map: {len(rows)} of {height} rows")
    for y, row in enumerate(rows):
        if len(row) != width:
            raise _fail(path, f"size mismatch: row {y} has {len(row)} characters, expected {width}")
    if any(line.strip() for line in lines[4 + height :]):
        raise _fail(path, f"size mismatch: more than {height} rows")
    grid = np.frombuffer("".join(rows).encode("ascii"), dtype=np.uint8).reshape(height, width)
    passable = np.isin(grid, np.frombuffer(b".GS", dtype=np.uint8))
    return np.ascontiguousarray(~passable)
