"""Exports of a dataset for other tools: the VPR benchmark layout and a plain CSV.

The VPR layout is the one that gmberton's VPR-datasets-downloader writes and
VPR-methods-evaluation reads::

    OUT/images/test/database/@E@N@ZN@ZL@LAT@LON@UTIME@@HEADING@@@@TIMESTAMP@NOTE@.jpg
    OUT/images/test/queries/...

The fields, split on ``@``, are: UTM easting, UTM northing, zone number, zone
letter, latitude, longitude, panorama id, tile number, heading, pitch, roll,
height, timestamp (``YYYYMMDD_hhmmss``, UTC), note, extension, in the order and
number formats of the downloader's ``get_dst_image_name``. The panorama-id field holds
the frame's NCLT ``utime`` (microseconds), which keeps names unique and exact; the
note names the session. VPR-methods-evaluation reads fields 1 and 2
(``path.split("@")[1:3]``) as the UTM position. Easting/northing carry 2
decimals (1 cm); we round rather than truncate, so a name is within 0.5 cm of the pose.

Positions: a frame's local pose (NCLT ground-truth frame: x north, y east,
metres) is placed in the UTM grid by a translation,
``easting = origin_easting + y`` and ``northing = origin_northing + x``; distances
between frames are therefore the local frame's exactly, which is what VPR recall
at 25 m needs (grid convergence and scale are ignored: absolute positions are
approximate by up to a few parts in a hundred of the distance to the origin).
The default origin is the origin of NCLT's local frame, lat 42.293906, lon
-83.708560 (``lat0 = 0.738167915410646``, ``lon0 = -1.46098999043982`` rad in
NCLT's ``read_gps.py``), in zone 17T; latitude and longitude in the names are the
inverse UTM projection of (easting, northing).
"""

from __future__ import annotations

import csv
import datetime
import io
import math
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np

from common.files import atomic_write_bytes, atomic_write_text
from s3g.datasets import SessionData, load_session
from s3g.places import PlaceGrid

__all__ = [
    "UtmOrigin",
    "NCLT_ORIGIN",
    "utm_from_latlon",
    "latlon_from_utm",
    "vpr_name",
    "parse_vpr_name",
    "export_vpr",
    "export_csv",
]

_A, _F, _K0 = 6378137.0, 1 / 298.257223563, 0.9996  # WGS84, UTM scale
_N = _F / (2 - _F)
_AA = _A / (1 + _N) * (1 + _N**2 / 4 + _N**4 / 64)
_ALPHA = (_N / 2 - 2 * _N**2 / 3 + 5 * _N**3 / 16, 13 * _N**2 / 48 - 3 * _N**3 / 5, 61 * _N**3 / 240)
_BETA = (_N / 2 - 2 * _N**2 / 3 + 37 * _N**3 / 96, _N**2 / 48 + _N**3 / 15, 17 * _N**3 / 480)
_DELTA = (2 * _N - 2 * _N**2 / 3 - 2 * _N**3, 7 * _N**2 / 3 - 8 * _N**3 / 5, 56 * _N**3 / 15)
_BANDS = "CDEFGHJKLMNPQRSTUVWXX"


def _central_meridian(zone: int) -> float:
    return math.radians(6 * zone - 183)


def utm_from_latlon(lat: float, lon: float, zone: int | None = None) -> tuple[float, float, int, str]:
    """WGS84 latitude, longitude (degrees) -> (easting, northing, zone number, zone letter), Krueger series.

    Northern hemisphere only (the false northing of the south is not applied).
    """
    if not (0 <= lat <= 84 and -180 <= lon < 180):
        raise ValueError(f"utm: latitude {lat} / longitude {lon} outside the northern UTM zones")
    zone = int((lon + 180) // 6) + 1 if zone is None else zone
    phi, lam = math.radians(lat), math.radians(lon) - _central_meridian(zone)
    c = 2 * math.sqrt(_N) / (1 + _N)
    t = math.sinh(math.atanh(math.sin(phi)) - c * math.atanh(c * math.sin(phi)))
    xi, eta = math.atan2(t, math.cos(lam)), math.atanh(math.sin(lam) / math.sqrt(1 + t * t))
    e = eta + sum(a * math.cos(2 * k * xi) * math.sinh(2 * k * eta) for k, a in enumerate(_ALPHA, 1))
    n = xi + sum(a * math.sin(2 * k * xi) * math.cosh(2 * k * eta) for k, a in enumerate(_ALPHA, 1))
    return 500000.0 + _K0 * _AA * e, _K0 * _AA * n, zone, _BANDS[int((lat + 80) // 8)]


def latlon_from_utm(easting: float, northing: float, zone: int) -> tuple[float, float]:
    """(easting, northing) in a northern UTM ``zone`` -> WGS84 (latitude, longitude), degrees."""
    xi, eta = northing / (_K0 * _AA), (easting - 500000.0) / (_K0 * _AA)
    xi1 = xi - sum(b * math.sin(2 * k * xi) * math.cosh(2 * k * eta) for k, b in enumerate(_BETA, 1))
    eta1 = eta - sum(b * math.cos(2 * k * xi) * math.sinh(2 * k * eta) for k, b in enumerate(_BETA, 1))
    chi = math.asin(math.sin(xi1) / math.cosh(eta1))
    phi = chi + sum(d * math.sin(2 * k * chi) for k, d in enumerate(_DELTA, 1))
    lam = _central_meridian(zone) + math.atan2(math.sinh(eta1), math.cos(xi1))
    return math.degrees(phi), math.degrees(lam)


@dataclass(frozen=True)
class UtmOrigin:
    """Where the local frame's origin (x = y = 0) lies in the UTM grid.

    Attributes:
        easting, northing: metres in zone ``zone``/``letter``.
        zone: UTM zone number (1..60).
        letter: latitude band letter.
    """

    easting: float
    northing: float
    zone: int
    letter: str

    @classmethod
    def from_latlon(cls, lat: float, lon: float) -> UtmOrigin:
        """The origin at WGS84 ``lat``, ``lon`` (degrees), in its own zone."""
        return cls(*utm_from_latlon(lat, lon))

    def to_utm(self, x: float, y: float) -> tuple[float, float]:
        """Local (x north, y east) metres -> (easting, northing)."""
        return self.easting + float(y), self.northing + float(x)


#: Origin of NCLT's local ground-truth frame (NCLT's read_gps.py), zone 17T.
NCLT_ORIGIN = UtmOrigin.from_latlon(math.degrees(0.738167915410646), math.degrees(-1.46098999043982))


def _coord(v: float, left: int, right: int) -> str:
    """Zero-padded fixed-point text as VPR-datasets-downloader writes it: ``left`` digits before the
    point including the sign, ``right`` after (``_coord(-83.70856, 4, 5) == "-083.70856"``)."""
    sign = "-" if v < 0 else ""
    return f"{sign}{abs(v):0{left - len(sign) + right + 1}.{right}f}"


def _timestamp(utime: int) -> str:
    """``YYYYMMDD_hhmmss`` (UTC) of a utime in microseconds, the downloader's timestamp format."""
    stamp = datetime.datetime.fromtimestamp(int(utime) // 1_000_000, tz=datetime.timezone.utc)
    return stamp.strftime("%Y%m%d_%H%M%S")


def vpr_name(origin: UtmOrigin, pose: np.ndarray, utime: int, note: str) -> str:
    """The file name of a frame at ``pose`` (x, y, z, roll, pitch, yaw; NED) in the VPR layout.

    Heading is the compass heading in degrees (0 north, 90 east) of the NED yaw; the
    panorama id is ``utime``; the timestamp is ``utime`` as ``YYYYMMDD_hhmmss`` (UTC); note
    names the session.
    """
    e, n = origin.to_utm(pose[0], pose[1])
    lat, lon = latlon_from_utm(e, n, origin.zone)
    heading = int(round(math.degrees(float(pose[5])))) % 360
    return (
        f"@{_coord(e, 7, 2)}@{_coord(n, 7, 2)}@{origin.zone:02d}@{origin.letter}@{_coord(lat, 3, 5)}"
        f"@{_coord(lon, 4, 5)}@{int(utime)}@@{heading:03d}@@@@{_timestamp(utime)}@{note}@.jpg"
    )


def parse_vpr_name(name: str) -> tuple[float, float]:
    """(easting, northing) of a VPR file name, read as VPR-methods-evaluation does: fields 1, 2 of ``split("@")``."""
    fields = Path(name).name.split("@")
    if len(fields) < 3:
        raise ValueError(f"{name}: not a VPR file name (@easting@northing@...)")
    return float(fields[1]), float(fields[2])


def _jpeg(path: Path | None, session: str, utime: int, quality: int) -> bytes:
    if path is None:
        raise ValueError(f"session {session!r}: frame {utime} has no RGB image")
    img = cv2.imread(str(path), cv2.IMREAD_COLOR)
    if img is None:
        raise ValueError(f"{path}: not a readable image")
    ok, buf = cv2.imencode(".jpg", img, [cv2.IMWRITE_JPEG_QUALITY, quality])
    if not ok:
        raise ValueError(f"{path}: JPEG encoding failed")
    return buf.tobytes()


def export_vpr(
    data: str | Path,
    database: str,
    queries: str,
    out: str | Path,
    *,
    origin: UtmOrigin = NCLT_ORIGIN,
    quality=95,
    rig: str | None = None,
    camera: str = "Cam5",
) -> dict[str, int]:
    """Write ``database`` and ``queries`` sessions of ``data`` as ``OUT/images/test/{database,queries}``.

    ``rig`` and ``camera`` pick the frames (see :func:`s3g.datasets.load_session`); the poses
    are the rig's ground truth.

    Returns:
        frames written per folder, ``{"database": n, "queries": m}``.

    Raises:
        DatasetError: a missing session; ValueError: a frame without RGB image.
    """
    counts = {}
    for split, session in (("database", database), ("queries", queries)):
        folder = Path(out) / "images" / "test" / split
        folder.mkdir(parents=True, exist_ok=True)
        frames = load_session(data, session, require_images=True, rig=rig, camera=camera)
        for f in frames:
            atomic_write_bytes(
                folder / vpr_name(origin, f.pose, f.utime, session), _jpeg(f.image_path, session, f.utime, quality)
            )
        counts[split] = len(frames)
    return counts


def _rows(root: Path, split: str, data: SessionData, grid: PlaceGrid) -> list[list]:
    places = grid.classify(data.poses[:, :2])
    rows = []
    for f, c in zip(data.frames, places, strict=True):
        path = f.image_path if f.image_path is not None else f.label_path
        rel = path.relative_to(root).as_posix() if path.is_relative_to(root) else str(path)
        rows.append(
            [rel, f"{f.pose[0]:.4f}", f"{f.pose[1]:.4f}", f"{f.pose[5]:.6f}", int(c), split, data.name, f.utime]
        )
    return rows


def export_csv(data: str | Path, database: str, queries: str, out: str | Path, *, nx: int = 10, ny: int = 10) -> int:
    """Write one CSV row per frame of both sessions; returns the number of rows.

    Columns: ``path`` (the RGB image, else the label PNG, relative to ``data``), ``x``,
    ``y`` (metres, north and east), ``yaw`` (radians, NED), ``place_class`` (the
    ``nx`` x ``ny`` grid over the database poses), ``split`` (``database`` or
    ``queries``), ``session`` and ``utime``.
    """
    root = Path(data)
    db, q = load_session(root, database), load_session(root, queries)
    grid = PlaceGrid.from_poses(db.poses[:, :2], nx=nx, ny=ny)
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["path", "x", "y", "yaw", "place_class", "split", "session", "utime"])
    rows = _rows(root, "database", db, grid) + _rows(root, "queries", q, grid)
    w.writerows(rows)
    atomic_write_text(Path(out), buf.getvalue())
    return len(rows)
