"""`s3g export vpr|csv` on a tiny render: names parse back to the poses, the CSV holds every frame."""

from __future__ import annotations

import csv
import math
import re

import cv2
import numpy as np
import pytest
from tiny_data import SIZE, render_tiny

from experiments.cli import main
from experiments.report.vpr_export import (
    NCLT_ORIGIN,
    UtmOrigin,
    _coord,
    latlon_from_utm,
    parse_vpr_name,
    utm_from_latlon,
)
from s3g.datasets import load_session


@pytest.fixture(scope="module")
def data(tmp_path_factory):
    return render_tiny(tmp_path_factory.mktemp("export"))


def test_utm_round_trip_and_nclt_origin():
    # NCLT's origin lies in zone 17T, on the University of Michigan north campus.
    assert (NCLT_ORIGIN.zone, NCLT_ORIGIN.letter) == (17, "T")
    assert 276_000 < NCLT_ORIGIN.easting < 278_000 and 4_685_000 < NCLT_ORIGIN.northing < 4_687_000
    lat, lon = latlon_from_utm(NCLT_ORIGIN.easting, NCLT_ORIGIN.northing, 17)
    assert lat == pytest.approx(math.degrees(0.738167915410646), abs=1e-8)  # 1 mm
    assert lon == pytest.approx(math.degrees(-1.46098999043982), abs=1e-8)  # 1 mm
    # On the central meridian: easting 500 km; northing the meridian arc to 1 degree (110,574.4 m) times 0.9996.
    e, n, zone, _ = utm_from_latlon(1.0, -81.0)
    assert zone == 17 and e == pytest.approx(500_000.0, abs=1e-6) and n == pytest.approx(0.9996 * 110_574.4, abs=1.0)


def test_vpr_names_parse_back_to_the_poses(data, tmp_path, capsys):
    out = tmp_path / "vpr"
    rc = main(["export", "vpr", "--data", str(data), "--database", "WI", "--queries", "SP", "--out", str(out)])
    assert rc == 0, capsys.readouterr().err
    for split, session in (("database", "WI"), ("queries", "SP")):
        folder = out / "images" / "test" / split
        names = sorted(p.name for p in folder.glob("*.jpg"))
        frames = load_session(data, session)
        assert len(names) == len(frames) > 0
        by_utime = {int(n.split("@")[7]): n for n in names}  # field 7: the panorama id, here the utime
        for f in frames:
            name = by_utime[f.utime]
            fields = name.split("@")
            # The downloader's order: @E@N@zone@letter@lat@lon@pano@tile@heading@pitch@roll@height@time@note@.jpg
            assert len(fields) == 16 and fields[0] == "" and fields[-1] == ".jpg" and fields[14] == session
            assert re.fullmatch(r"\d{8}_\d{6}", fields[13])  # YYYYMMDD_hhmmss, as its is_valid_timestamp wants
            assert re.fullmatch(r"\d{7}\.\d{2}", fields[1]) and re.fullmatch(r"-\d{3}\.\d{5}", fields[6])
            east, north = parse_vpr_name(name)  # as VPR-methods-evaluation reads it
            assert abs(east - NCLT_ORIGIN.easting - f.pose[1]) <= 0.005
            assert abs(north - NCLT_ORIGIN.northing - f.pose[0]) <= 0.005
            img = cv2.imread(str(folder / name))
            assert img is not None and img.shape == (SIZE[1], SIZE[0], 3)


def test_vpr_origin_option_and_errors(data, tmp_path, capsys):
    out = tmp_path / "v2"
    base = ["export", "vpr", "--data", str(data), "--database", "WI", "--queries", "SP", "--out", str(out)]
    assert main(base + ["--origin", "48.0,11.0"]) == 0
    origin = UtmOrigin.from_latlon(48.0, 11.0)
    assert origin.zone == 32 and origin.letter == "U"
    name = next((out / "images" / "test" / "queries").glob("*.jpg")).name
    assert name.split("@")[3:5] == ["32", "U"]
    capsys.readouterr()
    assert main(base + ["--rig", "stereo"]) == 2
    assert "stereo" in capsys.readouterr().err
    assert main(base + ["--rig", "car-forward", "--camera", "Cam3"]) == 2
    assert "Cam3" in capsys.readouterr().err
    assert main(base + ["--origin", "north"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--origin" in err


def test_csv_export(data, tmp_path, capsys):
    out = tmp_path / "frames.csv"
    rc = main(["export", "csv", "--data", str(data), "--database", "WI", "--queries", "SP", "--out", str(out)])
    assert rc == 0
    rows = list(csv.DictReader(out.open()))
    wi, sp = load_session(data, "WI"), load_session(data, "SP")
    assert len(rows) == len(wi) + len(sp)
    assert [r["split"] for r in rows] == ["database"] * len(wi) + ["queries"] * len(sp)
    first = rows[0]
    assert (data / first["path"]).is_file() and first["path"].startswith("images/WI/")
    assert float(first["x"]) == pytest.approx(wi.frames[0].pose[0], abs=1e-4)
    assert float(first["yaw"]) == pytest.approx(wi.frames[0].pose[5], abs=1e-6)
    classes = np.array([int(r["place_class"]) for r in rows])
    assert classes.min() >= 0 and classes.max() < 100 and len(set(classes[: len(wi)])) > 1


def test_coordinate_text_matches_the_downloader():
    # The doctest values of VPR-datasets-downloader's format_coord.
    assert _coord(1.1, 3, 3) == "001.100" and _coord(-0.123, 3, 3) == "-00.123"


def test_vpr_export_of_a_second_rig(tmp_path, capsys):
    data = render_tiny(tmp_path)
    rc = main(
        ["render", "--world", str(tmp_path / "world.json"), "--sessions", "WI,SP", "--out", str(data)]
        + ["--rig", "ground-robot", "--size", "32x24", "--step", "6", "--workers", "1", "--depth", "--no-progress"]
    )
    assert rc == 0, capsys.readouterr().err
    out = tmp_path / "vpr-robot"
    argv = ["export", "vpr", "--data", str(data), "--database", "WI", "--queries", "SP", "--out", str(out)]
    assert main(argv + ["--rig", "ground-robot"]) == 0, capsys.readouterr().err
    names = sorted((out / "images" / "test" / "queries").glob("*.jpg"))
    frames = load_session(data, "SP", rig="ground-robot", camera="Cam0")
    assert len(names) == len(frames) > 0
    img = cv2.imread(str(names[0]))
    assert img.shape == (24, 32, 3)  # the rig's frames, not the default camera's 52x40
