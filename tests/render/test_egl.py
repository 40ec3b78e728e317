"""The optional EGL plugin: its labels match TinyRenderer's on >= 99 % of pixels.

Run in a subprocess: a broken EGL/driver stack can crash the interpreter.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from render.renderer import egl_available

SCRIPT = r"""
import json, sys
sys.path.insert(0, sys.argv[1])
import numpy as np
from render_scenes import make_scene
from render.camera import CameraPose, CameraSpec
from render.renderer import RenderError, SceneRenderer
cam = CameraSpec(64, 80, 40.0)
poses = [CameraPose(0.0, 0.0, 1.5, 0.0), CameraPose(-3.0, 1.0, 1.4, 0.4, -0.05),
         CameraPose(2.0, -1.0, 1.6, 2.5, 0.03), CameraPose(8.0, 4.0, 1.5, -1.2)]
scene = make_scene()
try:
    egl = SceneRenderer(scene, cam, egl=True)
except RenderError as exc:
    print(json.dumps({"skip": str(exc)})); sys.exit(0)
with SceneRenderer(scene, cam) as tiny, egl:
    agree = [float((tiny.render(p).train_id == egl.render(p).train_id).mean()) for p in poses]
print(json.dumps({"agree": agree}))
"""


@pytest.mark.skipif(not egl_available(), reason="pybullet's eglRenderer plugin is not installed")
def test_egl_labels_match_tinyrenderer():
    here = Path(__file__).parent
    proc = subprocess.run(
        [sys.executable, "-c", SCRIPT, str(here)], capture_output=True, text=True, timeout=120, cwd=here.parents[1]
    )
    lines = [ln for ln in proc.stdout.splitlines() if ln.startswith("{")]
    if proc.returncode != 0 or not lines:
        pytest.skip(f"EGL plugin does not run here (exit {proc.returncode}): {proc.stderr.strip()[-200:]}")
    out = json.loads(lines[-1])
    if "skip" in out:
        pytest.skip(out["skip"])
    assert min(out["agree"]) >= 0.99, out
