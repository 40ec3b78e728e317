"""Strict world files: an unknown key at any level or a non-finite number is an error naming the field."""

import json

import pytest

from worlds import World, WorldError, load_config, load_world


def _mutate(text, fn):
    doc = json.loads(text)
    fn(doc)
    return json.dumps(doc)  # allow_nan: NaN and Infinity reach the file as the tokens json.loads accepts


@pytest.mark.parametrize(
    "fn, field",
    [
        (lambda d: d.update(comment="hi"), "bad.json: comment: unknown field"),
        (lambda d: d["config"].update(colour="red"), "bad.json: config.colour: unknown field"),
        (lambda d: d["layout"]["buildings"][0].update(colour="red"), "layout.buildings[0].colour: unknown field"),
        (lambda d: d["route"].update(speed=3), "route.speed: unknown field"),
        (lambda d: d["sessions"][2].update(weather="fog"), "sessions[2].weather: unknown field"),
        (lambda d: d["layout"].update(lakes=[]), "layout.lakes: unknown field"),
        (lambda d: d["layout"]["buildings"][0]["rects"][0].__setitem__(0, float("nan")), "buildings[0].rects[0][0]"),
        (lambda d: d["route"]["points"][1].__setitem__(1, float("inf")), "route.points[1][1]"),
        (lambda d: d["config"].update(size_x=float("inf")), "config.size_x"),
        (lambda d: d["layout"]["trees"][0].update(height=float("-inf")), "layout.trees[0].height"),
    ],
)
def test_unknown_keys_and_non_finite_values_are_named(tiny, fn, field):
    with pytest.raises(WorldError) as exc:
        World.from_json(_mutate(tiny.to_json(), fn), source="bad.json")
    assert field in str(exc.value) and "\n" not in str(exc.value)


def test_overflowing_number_is_not_finite(tiny, tmp_path):
    """``1e999`` parses as infinity: rejected like the Infinity token."""
    text = tiny.to_json().replace('"size_x":110.0', '"size_x":1e999')
    assert "1e999" in text
    (tmp_path / "w.json").write_text(text)
    with pytest.raises(WorldError, match=r"w\.json: config\.size_x: expected a finite number"):
        load_world(tmp_path / "w.json")


@pytest.mark.parametrize(
    "text, field",
    [
        ("size_x = 100.0\n[world]\nsize_y = 100.0\n", "size_x: unknown field"),
        ('[world]\nsize_x = 100.0\ncolour = "red"\n', "config.colour: unknown field"),
        ("size_x = inf\n", "config.size_x: expected a finite number"),
        ("[world]\nroute_length = nan\n", "config.route_length: expected a finite number"),
        ("preset = [1]\n", "preset: unknown preset"),
    ],
)
def test_config_file_strict(tmp_path, text, field):
    p = tmp_path / "c.toml"
    p.write_text(text)
    with pytest.raises(WorldError) as exc:
        load_config(p)
    assert field in str(exc.value)
