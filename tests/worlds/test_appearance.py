"""Appearance factors: seeded textures, per-session looks, the appearance shift, lighting; labels never move."""

from __future__ import annotations

import numpy as np
import pytest

from worlds import Lighting, WorldError, build_scene, make_session, with_session
from worlds.appearance import material_look, session_lighting, session_look, sky_panorama
from worlds.classes import TERRAIN
from worlds.ground import ground_map
from worlds.textures import TEXTURE_KINDS, material_texture, periodic_noise, split_albedo


@pytest.mark.parametrize("kind", TEXTURE_KINDS)
def test_textures_are_deterministic_and_seeded(kind):
    a = material_texture(kind, (120, 110, 90), seed=3, snow=0.5)
    assert a.shape == (64, 64, 3) and a.dtype == np.uint8 and not a.flags.writeable
    assert np.array_equal(a, material_texture(kind, (120, 110, 90), seed=3, snow=0.5))
    assert not np.array_equal(a, material_texture(kind, (120, 110, 90), seed=4, snow=0.5))
    assert a.reshape(-1, 3).std(0).max() > 3  # detail, not a flat colour


def test_unknown_texture_kind_is_refused():
    with pytest.raises(ValueError, match="texture kind.*'velvet'"):
        material_texture("velvet", (1, 2, 3), seed=0)


def test_snow_covers_about_the_asked_fraction_of_a_roof():
    white = [(material_texture("roof", (85, 80, 78), 5, snow=s).min(axis=2) > 200).mean() for s in (0.0, 0.5, 1.0)]
    assert white[0] == 0 and 0.3 < white[1] < 0.7 and white[2] > 0.8


def test_periodic_noise_tiles_without_a_seam():
    n = periodic_noise(np.random.default_rng(0), (64, 64), (6.0, 6.0))
    assert abs(float(n.mean())) < 1e-5 and abs(float(n.std()) - 1) < 1e-4
    inner = np.abs(np.diff(n, axis=1)).mean()
    seam = np.abs(n[:, 0] - n[:, -1]).mean()  # across the wrap: as smooth as inside
    assert seam < 2 * inner


def test_split_albedo_reproduces_the_tile():
    tile = np.array([[[200, 100, 50], [100, 50, 25]]], np.uint8)
    rgba, tex = split_albedo(tile)
    np.testing.assert_allclose(rgba, [200 / 255, 100 / 255, 50 / 255, 1.0], rtol=1e-6)
    np.testing.assert_array_equal(tex, [[[255, 255, 255], [128, 128, 128]]])  # 100/200*255 = 127.5 -> 128
    np.testing.assert_allclose(tex / 255.0 * rgba[:3] * 255, tile, atol=0.5)


def test_two_sessions_of_one_season_differ_in_look():
    a, b = make_session(0, "SPa", "spring", "2012-04-02"), make_session(0, "SPb", "spring", "2012-04-02")
    assert a.appearance_seed != b.appearance_seed and a.season_seed == b.season_seed
    for material in ("wall0", "crown", "metal"):  # textured or flat, the colours differ
        (ra, ta), (rb, tb) = material_look(material, a), material_look(material, b)
        shown_a = ra[:3] * (1 if ta is None else ta / 255.0)
        shown_b = rb[:3] * (1 if tb is None else tb / 255.0)
        assert np.abs(shown_a - shown_b).mean() > 0.01, material
    assert session_lighting(a) != session_lighting(b)


def test_shift_zero_is_nominal_and_one_is_strong():
    spec = make_session(0, "EX", "spring", "2012-05-11")
    assert session_look(spec.replace(appearance_shift=0.0)) == session_look(spec)
    tiny = session_lighting(spec.replace(appearance_shift=1e-6))
    nominal = session_lighting(spec)
    assert abs(tiny.exposure - nominal.exposure) < 1e-5 and abs(tiny.ambient - nominal.ambient) < 1e-5
    strong = spec.replace(appearance_shift=1.0)
    lut0, lut1 = nominal.tone_lut().astype(int), session_lighting(strong).tone_lut().astype(int)
    assert np.abs(lut1 - lut0).mean() > 25  # exposure / white balance moved a lot
    assert not np.array_equal(sky_panorama(spec), sky_panorama(strong))


def test_lighting_values_are_validated_naming_the_field():
    for kwargs, field in [
        ({"ambient": -0.1}, "lighting.ambient"),
        ({"diffuse": 1.5}, "lighting.diffuse"),
        ({"exposure": 0.0}, "lighting.exposure"),
        ({"gamma": float("nan")}, "lighting.gamma"),
        ({"white_balance": (1.0, 1.0)}, "lighting.white_balance"),
        ({"white_balance": (1.0, -1.0, 1.0)}, "lighting.white_balance"),
    ]:
        with pytest.raises(WorldError, match=field) as e:
            Lighting(**kwargs)
        assert "\n" not in str(e.value)


def test_tone_lut_hand_computed():
    lut = Lighting(exposure=2.0, white_balance=(1.0, 0.5, 1.0)).tone_lut()
    assert lut[100].tolist() == [200, 100, 200] and lut[200].tolist() == [255, 200, 255]
    g = Lighting(gamma=2.0).tone_lut()
    assert g[255].tolist() == [255] * 3 and g[128].tolist() == [64] * 3  # 255 * (128/255)^2 = 64.25
    assert Lighting().identity_tone and np.array_equal(Lighting().tone_lut()[:, 0], np.arange(256))


def test_appearance_factors_leave_ground_labels_and_geometry_alone(tiny):
    spec = tiny.session("EX")
    base = build_scene(tiny, "EX")
    for changed in (spec.replace(appearance_seed=spec.appearance_seed + 1), spec.replace(appearance_shift=1.0)):
        other = build_scene(with_session(tiny, changed), "EX")
        assert np.array_equal(base.ground.train_id, other.ground.train_id)
        assert np.abs(base.ground.rgb.astype(int) - other.ground.rgb.astype(int)).mean() > 3
        assert [p.name for p in base.parts] == [p.name for p in other.parts]
        assert all(
            np.array_equal(p.vertices, q.vertices) and np.array_equal(p.faces, q.faces) and p.train_id == q.train_id
            for p, q in zip(base.parts, other.parts, strict=True)
        )


def test_winter_snow_is_patchy_and_autumn_has_leaf_litter(small):
    wi, au = ground_map(small, small.session("WI")), ground_map(small, small.session("AU"))
    grass = wi.train_id == TERRAIN
    white = wi.rgb.min(axis=2) > 190
    assert 0.5 < white[grass].mean() < 0.97  # mostly snow, with bare patches
    leaf = (au.rgb[..., 0].astype(int) - au.rgb[..., 2] > 80) & (au.train_id == TERRAIN)
    assert leaf.mean() > 0.02


def test_wet_asphalt_is_darker(tiny):
    spec = tiny.session("SP")
    looks = {s: session_look(spec.replace(appearance_seed=s)) for s in range(40)}
    wet = next(s for s, k in looks.items() if k.wet > 0.5)
    dry = next(s for s, k in looks.items() if k.wet == 0)
    road = ground_map(tiny, spec).train_id == 0
    mean = {s: ground_map(tiny, spec.replace(appearance_seed=s)).rgb[road].mean() for s in (wet, dry)}
    assert mean[wet] < mean[dry] - 5
