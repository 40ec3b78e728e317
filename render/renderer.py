"""A pybullet renderer of one :class:`Scene`: RGB, trainId labels and depth per pose.

pybullet (or, with level of detail, :mod:`render.raster`) rasterizes only what stands on
the ground; the ground itself comes from :class:`render.ground.GroundCaster` and is
composited where the segmentation mask is empty (or where a part lies below the ground
plane, by the depth buffer). Objects stand on z = 0, so the ground never hides an object
above it, and a background pixel is ground if its ray points below the horizon
and sky otherwise.

Example:
    >>> import numpy as np
    >>> from worlds.scene import GroundMap, Scene
    >>> ground = GroundMap(np.zeros(2), 1.0, np.zeros((4, 4), np.uint8), np.zeros((4, 4, 3), np.uint8))
    >>> scene = Scene((), ground, np.array([70, 130, 180], np.uint8), np.array([0.0, 0.0, 1.0]))
    >>> with SceneRenderer(scene, CameraSpec(64, 80, 40.0)) as r:
    ...     frame = r.render(CameraPose(x=0.0, y=0.0, height=1.5, heading=0.0))
    >>> int(frame.train_id[0, 0]), int(frame.train_id[79, 31]), int(frame.train_id[79, 33])
    (10, 0, 9)
"""

from __future__ import annotations

import dataclasses
import hashlib
import tempfile
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np

from render.bullet import pb
from render.camera import CameraPose, CameraSpec
from render.ground import GroundCaster
from render.lod import LOD_TOLERANCE_PX, SUBPIXEL_PX, back_facing, face_planes, facing_groups, lod_levels, outside_view
from render.mesh_table import build_mesh_table
from render.meshes import shape_arrays, write_obj
from render.raster import Rasterizer
from render.sky import SKY_TRAIN_ID, Sky
from worlds.scene import Scene

__all__ = [
    "RenderedFrame",
    "SceneRenderer",
    "RenderError",
    "SKY_TRAIN_ID",
    "egl_available",
    "LOD_TOLERANCE_PX",
    "SUBPIXEL_PX",
]

# Lighting: the scene's ambient/diffuse (these are the defaults of worlds.scene.Lighting);
# specular off so that the ground's closed-form shading matches TinyRenderer's.
AMBIENT, DIFFUSE, SPECULAR = 0.6, 0.4, 0.0


class RenderError(ValueError):
    """The renderer cannot do what was asked (e.g. the EGL plugin does not load)."""


@dataclass(frozen=True, eq=False)
class RenderedFrame:
    """One rendered frame.

    Attributes:
        packed: (H, W, 4) uint8 per pixel R, G, B and Cityscapes trainId (sky = 10).
        depth: (H, W) float32 z-depth along the optical axis, metres, 0 for sky;
            (0, 0) when depth was not asked for.
    """

    packed: np.ndarray
    depth: np.ndarray

    @property
    def rgb(self) -> np.ndarray:
        """(H, W, 3) uint8 colour image."""
        return cv2.cvtColor(self.packed, cv2.COLOR_RGBA2RGB)

    @property
    def bgr(self) -> np.ndarray:
        """(H, W, 3) uint8 colour image in OpenCV's channel order (for writing)."""
        return cv2.cvtColor(self.packed, cv2.COLOR_RGBA2BGR)

    @property
    def train_id(self) -> np.ndarray:
        """(H, W) uint8 Cityscapes trainIds."""
        return cv2.extractChannel(self.packed, 3)


def _egl_plugin_path() -> str | None:
    # The plugin is a shared library next to pybullet; importing it as a module fails,
    # so only locate it.
    import importlib.util

    spec = importlib.util.find_spec("eglRenderer")
    return spec.origin if spec is not None and spec.origin else None


def egl_available() -> bool:
    """Whether pybullet's eglRenderer plugin exists in this install (not whether it loads)."""
    return _egl_plugin_path() is not None


class SceneRenderer:
    """Owns one pybullet DIRECT client holding one scene; use as a context manager.

    Args:
        scene: what to draw.
        camera: intrinsics; defaults to NCLT Cam5 at half scale.
        egl: render with the eglRenderer plugin (loaded before any body exists)
            instead of TinyRenderer. TinyRenderer stays the reference.
        shadows: let pybullet cast shadows (off by default: faster, and the
            ray-cast ground carries none).
        cull: skip parts whose bounding sphere lies wholly outside the view frustum.
        lod: level of detail (TinyRenderer only): draw a part's coarser mesh (``MeshPart.lods``)
            where its error spans at most :data:`LOD_TOLERANCE_PX` pixels, and no mesh where the
            part spans fewer than :data:`SUBPIXEL_PX`; off draws every part at full detail.
            Also skips the back faces of closed parts (``MeshPart.closed``: buildings), which
            changes no pixel. Levels follow each frame's pose, or :meth:`select_lod`'s poses once
            it is called (:mod:`render.lod`). :meth:`render` then draws with :mod:`render.raster`
            (TinyRenderer's conventions, far cheaper); :meth:`camera_image` stays pybullet's.

    Raises:
        RenderError: ``egl`` asked for but the plugin is missing or fails to load, or the
            scene's ``sky_texture`` is not (Hs, Ws, 3).

    The scene's :class:`~worlds.scene.Lighting` sets TinyRenderer's ambient and diffuse
    coefficients (the ray-cast ground uses the same) and the tone curve applied to every
    frame's RGB; its ``sky_texture`` panorama, when given, replaces the flat sky colour.
    """

    def __init__(
        self,
        scene: Scene,
        camera: CameraSpec | None = None,
        *,
        egl: bool = False,
        shadows: bool = False,
        cull: bool = True,
        lod: bool = False,
    ) -> None:
        self.scene = scene
        self.camera = camera or CameraSpec()
        self.egl = egl
        self.shadows = shadows
        self.cull = cull
        lit = scene.lighting
        # The tone curve (exposure, white balance): one LUT over pybullet's RGBA (it replaces the copy
        # that compositing needs anyway); the ground raster and the sky take it once, here.
        tone = None if lit.identity_tone else lit.tone_lut()
        try:
            self._sky = Sky(self.camera, scene.sky_rgb, scene.sky_texture, tone)
        except ValueError as e:
            raise RenderError(str(e)) from None
        self.lod = lod and not egl  # EGL draws transparent shapes too: hiding saves nothing there
        self._fixed_hidden: np.ndarray | None = None
        self._tmp = tempfile.TemporaryDirectory(prefix="s3g-render-")
        self._cid = pb.connect(pb.DIRECT)
        try:
            if egl:
                path = _egl_plugin_path()
                if path is None or pb.loadPlugin(path, "_eglRendererPlugin", physicsClientId=self._cid) < 0:
                    raise RenderError("--egl: pybullet's eglRenderer plugin is not available or failed to load")
            self._load(scene)
        except BaseException:
            self.close()
            raise
        self._tmp.cleanup()  # pybullet has read the files: a worker that ends by os._exit (no close()) leaves none
        self._proj = self.camera.projection_matrix(tiny_renderer=not egl)
        self._ambient, self._diffuse = float(lit.ambient), float(lit.diffuse)
        self._tone = None if tone is None else np.ascontiguousarray(np.hstack([tone, tone[:, :1]])[None])
        self._ground = GroundCaster(self.camera, scene.ground, scene.light_dir, self._ambient, self._diffuse, tone=tone)
        self._light = [float(v) for v in np.asarray(scene.light_dir, dtype=np.float64)]
        # Level-of-detail frames come from the numba rasterizer (TinyRenderer's conventions, far
        # cheaper); camera_image() stays pybullet's. The tone LUT's alpha column is the identity.
        self._raster = None
        if self.lod:
            table = build_mesh_table(self._meshes, scene.light_dir)
            self._raster = Rasterizer(table, self.camera, self._ambient, self._diffuse, tone)
        self._meshes = []

    # -- scene loading -------------------------------------------------------------
    def _texture_id(self, texture: np.ndarray, cache: dict[str, int]) -> int:
        tex = np.ascontiguousarray(texture, dtype=np.uint8)
        key = hashlib.sha1(tex.tobytes() + str(tex.shape).encode()).hexdigest()
        if key not in cache:
            path = Path(self._tmp.name) / f"tex_{key}.png"  # unique: pybullet caches by name
            cv2.imwrite(str(path), tex[..., ::-1])
            cache[key] = pb.loadTexture(str(path), physicsClientId=self._cid)
        return cache[key]

    def _body(self, k: int, level: int, part, rgba: list[float], textures: dict) -> tuple[int, object] | None:
        arr = shape_arrays(part)
        if len(arr.indices) == 0:
            return None
        cid = self._cid
        if self.egl:
            obj = Path(self._tmp.name) / f"part_{k:06d}.obj"
            write_obj(arr, obj)
            vs = pb.createVisualShape(pb.GEOM_MESH, fileName=str(obj), rgbaColor=rgba, physicsClientId=cid)
        else:
            vs = pb.createVisualShape(
                pb.GEOM_MESH,
                vertices=arr.vertices.tolist(),
                indices=arr.indices.tolist(),
                normals=arr.normals.tolist(),
                uvs=arr.uvs.tolist(),
                rgbaColor=rgba,
                physicsClientId=cid,
            )
        uid = pb.createMultiBody(baseMass=0, baseVisualShapeIndex=vs, physicsClientId=cid)
        # Coarser levels start hidden, so that a bare camera_image draws full detail only.
        pb.changeVisualShape(uid, -1, rgbaColor=rgba if level == 0 else rgba[:3] + [0.0], physicsClientId=cid)
        if part.texture is not None:
            pb.changeVisualShape(uid, -1, textureUniqueId=self._texture_id(part.texture, textures), physicsClientId=cid)
        return uid, arr

    def _variants(self, part) -> list[tuple[int, object, np.ndarray | None]]:
        """(level, mesh part, face planes or None) of each body of ``part``: level 0 first."""
        if not self.lod:
            return [(0, part, None)]
        full = [(0, part, None)]
        if part.closed and len(part.faces):
            full = [
                (0, dataclasses.replace(part, faces=part.faces[g]), face_planes(part.vertices, part.faces[g]))
                for g in facing_groups(part.vertices, part.faces)
            ]
        coarse = [
            (k + 1, dataclasses.replace(part, vertices=m.vertices, faces=m.faces), None)
            for k, m in enumerate(part.lods)
        ]
        return full + coarse

    def _load(self, scene: Scene) -> None:
        textures: dict[str, int] = {}
        lut, centres, radii, self._bodies, self._rgba, self._planes = [], [], [], [], [], []
        body_part, body_level, errors, p_centres, p_radii = [], [], [], [], []
        self._meshes = []  # (arrays, mesh part) of each body, for the rasterizer
        for k, part in enumerate(scene.parts):
            rgba = [float(c) for c in np.asarray(part.rgba, dtype=np.float64)]
            whole = shape_arrays(part)
            if len(whole.indices) == 0:
                continue
            for level, mesh, planes in self._variants(part):
                made = self._body(k, level, mesh, rgba, textures)
                if made is None:  # this level draws nothing of the part
                    continue
                uid, arr = made
                if uid != len(lut):
                    raise RenderError(f"pybullet gave body id {uid}, expected {len(lut)}")
                lut.append(int(part.train_id))
                centres.append(arr.centre)
                radii.append(arr.radius)
                self._bodies.append(uid)
                self._rgba.append(rgba)
                self._planes.append(planes)
                self._meshes.append((arr, mesh))
                body_part.append(len(errors))
                body_level.append(level)
            errors.append([0.0] + [m.error_m for m in part.lods] if self.lod else [0.0])
            p_centres.append(whole.centre)
            p_radii.append(whole.radius)
        # Indexed by the segmentation value: body uid, and -1 (background) -> last entry.
        self._lut = np.array(lut + [SKY_TRAIN_ID], dtype=np.uint8)
        self._centres = np.array(centres, dtype=np.float64).reshape(-1, 3)
        self._radii = np.array(radii, dtype=np.float64)
        self._body_part = np.array(body_part, dtype=np.int64)
        self._body_level = np.array(body_level, dtype=np.int64)
        self._hidden = self._body_level > 0
        width = max((len(e) for e in errors), default=1)
        self._errors = np.array([e + [np.inf] * (width - len(e)) for e in errors], dtype=np.float64).reshape(-1, width)
        self._part_centres = np.array(p_centres, dtype=np.float64).reshape(-1, 3)
        self._part_radii = np.array(p_radii, dtype=np.float64)

    # -- per frame -----------------------------------------------------------------
    def lod_levels(self, poses) -> np.ndarray:
        """(P,) int level of detail of each loaded part for ``poses``: 0 full, -1 not drawn
        (:func:`render.lod.lod_levels`); all zeros when level of detail is off."""
        if not self.lod:
            return np.zeros(len(self._part_radii), dtype=np.int64)
        eyes = np.array([[p.x, p.y, p.height] for p in poses], dtype=np.float64).reshape(-1, 3)
        return lod_levels(
            self._part_centres, self._part_radii, self._errors, eyes, self.camera.focal_px, self.camera.near
        )

    def _lod_hidden(self, poses) -> np.ndarray:
        """(B,) bool: bodies left out for ``poses`` by level of detail and back faces."""
        hidden = self.lod_levels(poses)[self._body_part] != self._body_level
        if self.lod:
            eyes = np.array([[p.x, p.y, p.height] for p in poses], dtype=np.float64).reshape(-1, 3)
            for i, planes in enumerate(self._planes):
                if planes is not None and not hidden[i]:
                    hidden[i] = back_facing(planes, eyes)
        return hidden

    def select_lod(self, poses) -> None:
        """Fix the levels of detail (and back faces left out) for ``poses``, e.g. a block of the
        route's frames, until the next call.

        What a frame draws then depends on these poses only, not on the frame rendered, so
        every frame of a block is the same whichever of its frames a run renders.
        """
        self._fixed_hidden = self._lod_hidden(poses)

    def _apply_culling(self, pose: CameraPose) -> None:
        # Only TinyRenderer skips fully transparent shapes (they then cost nothing);
        # a shape moved out of view would still cost its vertex processing.
        if self.egl or not self._bodies or not (self.cull or self.lod):
            return
        hidden = self._frame_hidden(pose)
        for i in np.flatnonzero(hidden != self._hidden):
            rgba = self._rgba[i][:3] + [0.0] if hidden[i] else self._rgba[i]
            pb.changeVisualShape(self._bodies[i], -1, rgbaColor=rgba, physicsClientId=self._cid)
        self._hidden = hidden

    def _frame_hidden(self, pose: CameraPose) -> np.ndarray:
        """(B,) bool: bodies left out of the frame at ``pose`` (level of detail, back faces, culling)."""
        fixed = self._fixed_hidden
        hidden = fixed.copy() if fixed is not None else self._lod_hidden([pose])
        if self.cull:
            hidden |= outside_view(self._centres, self._radii, self.camera, pose)
        return hidden

    def camera_image(self, pose: CameraPose, *, flags: int = 0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The raw ``getCameraImage`` call: (rgba (H,W,4) uint8, zbuf (H,W) float32, seg (H,W) int32)."""
        cam = self.camera
        _, _, rgba, zbuf, seg = pb.getCameraImage(
            cam.width,
            cam.height,
            pose.view_matrix(),
            self._proj,
            lightDirection=self._light,
            lightColor=[1, 1, 1],
            shadow=int(self.shadows),
            lightAmbientCoeff=self._ambient,
            lightDiffuseCoeff=self._diffuse,
            lightSpecularCoeff=SPECULAR,
            renderer=pb.ER_BULLET_HARDWARE_OPENGL if self.egl else pb.ER_TINY_RENDERER,
            flags=flags,
            physicsClientId=self._cid,
        )
        shape = (cam.height, cam.width)
        return (
            np.asarray(rgba, np.uint8).reshape(shape + (4,)),
            np.asarray(zbuf, np.float32).reshape(shape),
            np.asarray(seg, np.int32).reshape(shape),
        )

    def render(self, pose: CameraPose, *, want_depth: bool = True) -> RenderedFrame:
        """Render one frame at ``pose`` (camera height above the ground plane)."""
        if self._raster is not None:
            self._hidden = self._frame_hidden(pose) if len(self._bodies) else self._hidden
            band = self._ground.cast(pose)
            sky = self._sky.pixels(pose, band.row0)
            return RenderedFrame(*self._raster.frame(pose, ~self._hidden, sky, band, want_depth))
        self._apply_culling(pose)
        rgba, zbuf, seg = self.camera_image(pose)
        cam = self.camera
        packed = (
            np.array(rgba, dtype=np.uint8, copy=True, order="C") if self._tone is None else cv2.LUT(rgba, self._tone)
        )
        packed[..., 3] = np.take(self._lut, seg, mode="wrap")  # seg -1 (background) -> the last entry
        bg = seg < 0
        # Pixels as one uint32 each, so compositing moves colour and class together.
        px = packed.view(np.uint32).reshape(cam.height, cam.width)
        band = self._ground.cast(pose)
        r0 = band.row0
        np.copyto(px[:r0], self._sky.pixels(pose, r0), where=bg[:r0])
        mask = None
        if r0 < cam.height:
            # Ground hides what lies behind it (parts below z = 0), compared in z-buffer
            # units with a small tolerance so that a wall's foot stays the wall.
            t = band.depth * (1 + 1e-4) + 1e-3
            zthr = ((cam.far - cam.far * cam.near / t) / (cam.far - cam.near)).astype(np.float32)
            mask = bg[r0:] | (zbuf[r0:] > zthr[:, None])
            np.copyto(px[r0:], band.packed.view(np.uint32).reshape(mask.shape), where=mask)
        if want_depth:
            depth = np.where(bg, np.float32(0), cam.zbuffer_to_depth(zbuf))
            if mask is not None:
                np.copyto(depth[r0:], band.depth.astype(np.float32)[:, None], where=mask)
        else:
            depth = np.zeros((0, 0), np.float32)
        return RenderedFrame(packed, depth)

    # -- lifetime ------------------------------------------------------------------
    def close(self) -> None:
        """Disconnect the client (idempotent); the temporary mesh/texture files are gone since loading."""
        if getattr(self, "_cid", None) is not None:
            try:
                pb.disconnect(physicsClientId=self._cid)
            except pb.error:
                pass
            self._cid = None
        self._tmp.cleanup()

    def __enter__(self) -> SceneRenderer:
        return self

    def __exit__(self, *exc) -> None:
        self.close()
