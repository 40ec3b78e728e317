"""Presets, validation and loading configs from TOML and JSON."""

import json

import pytest

from worlds import WorldConfig, WorldError, load_config


def test_presets():
    assert WorldConfig.preset("tiny").route_length == 100.0
    assert WorldConfig.preset("campus").size_x >= 400
    with pytest.raises(WorldError, match="preset: unknown preset 'huge'"):
        WorldConfig.preset("huge")


@pytest.mark.parametrize(
    "field, value",
    [
        ("size_x", -1.0),
        ("road_width", float("nan")),
        ("evergreen_fraction", 1.5),
        ("diagonal_count", -1),
        ("ground_resolution", 2.0),
    ],
)
def test_bad_values_name_the_field(field, value):
    with pytest.raises(WorldError, match=field):
        WorldConfig(**{field: value})


def test_load_toml_and_json(tmp_path):
    t = tmp_path / "w.toml"
    t.write_text('preset = "tiny"\nroute_length = 80.0\nroute_closed = false\n')
    cfg = load_config(t)
    assert cfg.name == "tiny" and cfg.route_length == 80.0 and cfg.size_x == WorldConfig.preset("tiny").size_x
    j = tmp_path / "w.json"
    j.write_text(json.dumps(WorldConfig.preset("campus").to_dict()))
    assert load_config(j) == WorldConfig.preset("campus")
    bad = tmp_path / "bad.toml"
    bad.write_text("size_y = -3.0\n")
    with pytest.raises(WorldError, match=r"bad\.toml.*size_y"):
        load_config(bad)
    unk = tmp_path / "unk.json"
    unk.write_text('{"sizex": 3}')
    with pytest.raises(WorldError, match=r"unk\.json.*sizex"):
        load_config(unk)
    broken = tmp_path / "broken.toml"
    broken.write_text("size_x = = 3")
    with pytest.raises(WorldError, match="broken.toml"):
        load_config(broken)
