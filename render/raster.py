"""A z-buffered software rasterizer with TinyRenderer's conventions, compiled by numba.

:class:`render.renderer.SceneRenderer` draws its level-of-detail frames (``lod=True``, the
dataset writer's path) with it instead of pybullet's ``getCameraImage``: an empty TinyRenderer
frame already costs a buffer clear and readback, and every covered pixel a bounding-box loop
and a virtual shader call (``benchmarks/bench_render.py`` prints both).

It follows TinyRenderer (bullet3's ``examples/TinyRenderer``: ``TinyRenderer.cpp``, ``our_gl.cpp``)
so that labels agree with full-detail TinyRenderer frames pixel for pixel almost everywhere:

* projection: :meth:`render.camera.CameraSpec.projection_matrix` (``tiny_renderer=True``),
  viewport ``x = W/2 (ndc_x + 1)``, ``y = H/2 (ndc_y + 1)`` into a bottom-up buffer that is
  flipped into image rows; pixels are sampled at integer buffer coordinates;
* back faces are culled in world space (every part, not only closed ones: TinyRenderer does);
  triangles of under 0.005 square pixels are dropped; a pixel is inside where all screen
  barycentrics are >= 0 (ties drawn, the later triangle wins equal depth);
* a triangle with every corner in front of the eye keeps its fragments between the near and
  far planes only; one with a corner behind the eye is cut at the near plane (clip
  ``z = -w``) edge by edge and its fan drawn without that depth-range test;
* depth test on clip-space z interpolated with perspective-correct barycentrics, kept as
  float32; arithmetic in float32 with TinyRenderer's summation order, except for cut
  triangles, whose huge screen coordinates agree with it better in float64;
* colour: nearest texel of the wrapped, perspective-correct uv (rows from the bottom), times
  ``rgbaColor`` (truncated to 8 bits), Lambert ``ambient * c + diffuse * max(0, n.l) * c``
  with the normal normalized per pixel, truncated and clamped at 255, then the tone curve.

The ground and sky are not rasterized: the caller pre-fills the frame with them and passes
the ground's hiding depth as the initial z-buffer, so a part fragment is drawn only where it
lies in front of the ground (:mod:`render.ground`) and the sky stays where nothing is drawn.
Single-threaded by design: the dataset's worker processes are the parallelism, and each
frame's bytes depend on its inputs only.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from render.mesh_table import MeshTable, view_projection

__all__ = ["Rasterizer", "draw_meshes"]


@njit(cache=True, nogil=True)
def _fill(
    c, uv, grid, near_z, far_z, tw, th, toff, atlas, r0, g0, b0, amb, dif, nrm, light, tid, tone, packed, zbuf, depth
):
    """Rasterize one triangle of clip-space corners ``c`` (3, 4) with texture coordinates ``uv`` (3, 2).

    The arithmetic is in the dtype of ``c``, ``uv`` and ``grid`` ((max(W, H) + 1,) the numbers
    0, 1, ... and, last, W / 2, H / 2 and 1 in that dtype). Sums run from the last term, as
    TinyRenderer's; ``nrm`` (3,) and ``light`` (3,) float32.
    """
    h, w = zbuf.shape
    n = len(grid)
    hw, hh, one = grid[n - 3], grid[n - 2], grid[n - 1]
    if c[0, 3] == 0 or c[1, 3] == 0 or c[2, 3] == 0:
        return  # a corner on the eye plane has no screen position (TinyRenderer divides by zero there)
    # The viewport transform as TinyRenderer writes it: (W/2 x + W/2 w) / w.
    ax, ay = (hw * c[0, 0] + hw * c[0, 3]) / c[0, 3], (hh * c[0, 1] + hh * c[0, 3]) / c[0, 3]
    bx, by = (hw * c[1, 0] + hw * c[1, 3]) / c[1, 3], (hh * c[1, 1] + hh * c[1, 3]) / c[1, 3]
    cx, cy = (hw * c[2, 0] + hw * c[2, 3]) / c[2, 3], (hh * c[2, 1] + hh * c[2, 3]) / c[2, 3]
    if not (np.isfinite(ax) and np.isfinite(ay) and np.isfinite(bx) and np.isfinite(by)):
        return
    if not (np.isfinite(cx) and np.isfinite(cy)):
        return
    e1x, e1y = cx - ax, cy - ay  # C - A
    e2x, e2y = bx - ax, by - ay  # B - A
    uz = e1x * e2y - e2x * e1y
    if abs(uz) <= 1e-2:  # degenerate (TinyRenderer's threshold)
        return
    ccw = uz < 0  # the usual winding of a front face on screen
    xmin = max(0.0, min(ax, min(bx, cx)))
    xmax = min(w - 1.0, max(ax, max(bx, cx)))
    ymin = max(0.0, min(ay, min(by, cy)))
    ymax = min(h - 1.0, max(ay, max(by, cy)))
    if xmin > xmax or ymin > ymax:
        return
    # TinyRenderer walks columns, then rows; each pixel's outcome is the same either way, and
    # rows first walks memory in order.
    for py in range(int(ymin), int(np.floor(ymax)) + 1):
        dy = ay - grid[py]
        row = h - 1 - py
        for px in range(int(xmin), int(np.floor(xmax)) + 1):
            dx = ax - grid[px]
            ux = e2x * dy - dx * e2y
            uy = dx * e1y - e1x * dy
            if ccw and (ux > 0 or uy > 0):  # a negative barycentric, known without the divisions
                continue
            bb = uy / uz
            bc = ux / uz
            ba = one - (ux + uy) / uz
            if ba < 0 or bb < 0 or bc < 0:
                continue
            qa, qb, qc = ba / c[0, 3], bb / c[1, 3], bc / c[2, 3]
            qs = qa + qb + qc
            if qs == 0:
                continue
            qa, qb, qc = qa / qs, qb / qs, qc / qs
            z = c[2, 2] * qc + c[1, 2] * qb + c[0, 2] * qa
            z = np.float32(z)  # TinyRenderer's fragment depth and z-buffer are floats
            if z > zbuf[row, px] or z > far_z or z < near_z:
                continue
            zbuf[row, px] = z
            depth[row, px] = 1.0 / qs
            if tw > 0:
                u = uv[2, 0] * qc + uv[1, 0] * qb + uv[0, 0] * qa
                v = uv[2, 1] * qc + uv[1, 1] * qb + uv[0, 1] * qa
                ix = min(int((u - np.floor(u)) * tw), tw - 1)
                iy = min(int((v - np.floor(v)) * th), th - 1)
                k = toff + (th - 1 - iy) * tw + ix  # v runs up the texture
                ta, tb, tc = np.float32(atlas[k, 0]), np.float32(atlas[k, 1]), np.float32(atlas[k, 2])
            else:
                ta, tb, tc = np.float32(255.0), np.float32(255.0), np.float32(255.0)
            # The face normal interpolated and normalized per pixel, as TinyRenderer does.
            nx = nrm[0] * qc + nrm[0] * qb + nrm[0] * qa
            ny = nrm[1] * qc + nrm[1] * qb + nrm[1] * qa
            nz = nrm[2] * qc + nrm[2] * qb + nrm[2] * qa
            nn = nx * nx + ny * ny + nz * nz
            inv = one / np.sqrt(nn) if nn > 0 else nn  # a degenerate face: no diffuse term
            nx, ny, nz = nx * inv, ny * inv, nz * inv
            lam = dif * np.float32(max(0.0, nz * light[2] + ny * light[1] + nx * light[0]))
            ca = np.float32(int(ta * r0))
            cb = np.float32(int(tb * g0))
            cc = np.float32(int(tc * b0))
            packed[row, px, 0] = tone[min(int(amb * ca + lam * ca), 255), 0]
            packed[row, px, 1] = tone[min(int(amb * cb + lam * cb), 255), 1]
            packed[row, px, 2] = tone[min(int(amb * cc + lam * cc), 255), 2]
            packed[row, px, 3] = tid


@njit(cache=True, nogil=True)
def _draw(
    tris,
    uvs,
    normals,
    light,
    start,
    draw,
    train_id,
    rgb,
    tex_offset,
    tex_size,
    atlas,
    mvp,
    mvp32,
    grid,
    grid32,
    eye,
    near_z,
    far_z,
    ambient,
    diffuse,
    tone,
    packed,
    zbuf,
    depth,
):
    amb, dif = np.float32(ambient), np.float32(diffuse)
    nrm = np.empty(3, np.float32)
    clip = np.empty((3, 4), np.float64)  # the triangle's corners in clip space
    tuv = np.empty((3, 2), np.float64)
    poly = np.empty((6, 4), np.float64)  # the part of it beyond the near plane, 2 corners per edge
    puv = np.empty((6, 2), np.float64)
    tri = np.empty((3, 4), np.float64)
    tri_uv = np.empty((3, 2), np.float64)
    clip32 = np.empty((3, 4), np.float32)
    tuv32 = np.empty((3, 2), np.float32)
    for b in range(len(draw)):
        if not draw[b]:
            continue
        tw, th = tex_size[b, 0], tex_size[b, 1]
        toff = tex_offset[b]
        r0, g0, b0 = rgb[b, 0], rgb[b, 1], rgb[b, 2]
        tid = train_id[b]
        for t in range(start[b], start[b + 1]):
            s = 0.0
            for k in range(3):
                s += normals[t, k] * (eye[k] - tris[t, 0, k])
            if s <= 0.0:  # TinyRenderer's back-face test, in world space
                continue
            for k in range(3):
                nrm[k] = normals[t, k]
            n_front = 0
            for j in range(3):
                vx, vy, vz = tris[t, j, 0], tris[t, j, 1], tris[t, j, 2]
                for r in range(4):
                    clip[j, r] = mvp[r, 3] + mvp[r, 2] * vz + mvp[r, 1] * vy + mvp[r, 0] * vx
                tuv[j, 0], tuv[j, 1] = uvs[t, j, 0], uvs[t, j, 1]
                n_front += clip[j, 3] >= 0
            if n_front == 3:  # fragments nearer than the near plane (or beyond the far one) are dropped
                # In float32 like TinyRenderer here (pixels on edges agree); float64 where it clips,
                # which agrees better with it there (tests/render/test_raster.py).
                for j in range(3):
                    vx, vy, vz = np.float32(tris[t, j, 0]), np.float32(tris[t, j, 1]), np.float32(tris[t, j, 2])
                    for r in range(4):
                        clip32[j, r] = mvp32[r, 3] + mvp32[r, 2] * vz + mvp32[r, 1] * vy + mvp32[r, 0] * vx
                    tuv32[j, 0], tuv32[j, 1] = uvs[t, j, 0], uvs[t, j, 1]
                _fill(
                    clip32,
                    tuv32,
                    grid32,
                    near_z,
                    far_z,
                    tw,
                    th,
                    toff,
                    atlas,
                    r0,
                    g0,
                    b0,
                    amb,
                    dif,
                    nrm,
                    light,
                    tid,
                    tone,
                    packed,
                    zbuf,
                    depth,
                )
                continue
            if n_front == 0:
                continue
            # A corner behind the eye: TinyRenderer cuts the triangle at the near plane (clip z = -w)
            # edge by edge, keeping duplicate corners, and draws the fan of what is left whole.
            m = 0
            for j in range(3):
                k = (j + 1) % 3
                in_j = clip[j, 3] > 0 and clip[j, 2] > -clip[j, 3]
                in_k = clip[k, 3] > 0 and clip[k, 2] > -clip[k, 3]
                if not (in_j or in_k):
                    continue
                poly[m, :], puv[m, :] = clip[j, :], tuv[j, :]
                poly[m + 1, :], puv[m + 1, :] = clip[k, :], tuv[k, :]
                if in_j != in_k:
                    d0, d1 = clip[j, 2] + clip[j, 3], clip[k, 2] + clip[k, 3]
                    if d1 == d0:  # a corner behind the eye yet beyond the plane: no cut point
                        m = 0
                        break
                    factor = 1.0 / (d1 - d0)
                    o = m + 1 if in_j else m
                    for r in range(4):
                        poly[o, r] = (clip[j, r] * d1 - clip[k, r] * d0) * factor
                    for r in range(2):
                        puv[o, r] = (tuv[j, r] * d1 - tuv[k, r] * d0) * factor
                m += 2
            for f in range(1, m - 1):
                tri[0, :], tri[1, :], tri[2, :] = poly[0, :], poly[f, :], poly[f + 1, :]
                tri_uv[0, :], tri_uv[1, :], tri_uv[2, :] = puv[0, :], puv[f, :], puv[f + 1, :]
                _fill(
                    tri,
                    tri_uv,
                    grid,
                    -np.inf,
                    np.inf,
                    tw,
                    th,
                    toff,
                    atlas,
                    r0,
                    g0,
                    b0,
                    amb,
                    dif,
                    nrm,
                    light,
                    tid,
                    tone,
                    packed,
                    zbuf,
                    depth,
                )


def draw_meshes(
    table: MeshTable,
    draw: np.ndarray,
    mvp: np.ndarray,
    mvp32: np.ndarray,
    eye: np.ndarray,
    near: float,
    far: float,
    ambient: float,
    diffuse: float,
    tone: np.ndarray,
    packed: np.ndarray,
    zbuf: np.ndarray,
    depth: np.ndarray,
) -> None:
    """Draw the bodies with ``draw`` set into pre-filled buffers, in place.

    Args:
        table: the scene's meshes.
        draw: (B,) bool, which bodies to draw.
        mvp: (4, 4) float64 projection times view (:func:`view_projection`).
        mvp32: the same in float32.
        eye: (3,) float64 camera position, world metres (back faces are skipped early).
        near: near clip plane, metres.
        far: far clip plane, metres.
        ambient: Lambert ambient coefficient.
        diffuse: Lambert diffuse coefficient.
        tone: (256, 3) uint8 tone curve per channel (identity for none).
        packed: (H, W, 4) uint8 R, G, B, trainId; drawn pixels are overwritten.
        zbuf: (H, W) float32 clip-space z of the nearest fragment so far (the ground's hiding
            depth, or inf); updated.
        depth: (H, W) float32 z-depth, metres; drawn pixels are overwritten.
    """
    # Clip z of a fragment at eye depth d is ((f + n) d - 2 f n) / (f - n): -n at the near plane,
    # f at the far one. TinyRenderer drops fragments outside [-n, f], the planes recovered from
    # its float32 projection matrix as it does.
    h, w = zbuf.shape
    grid = np.concatenate([np.arange(max(w, h), dtype=np.float64), [w / 2, h / 2, 1.0]])
    m22 = np.float32(-(far + near) / (far - near))
    m23 = np.float32(-2 * far * near / (far - near))
    near_tr, far_tr = m23 / (m22 - np.float32(1)), m23 / (m22 + np.float32(1))
    _draw(
        table.tris,
        table.uvs,
        table.normals,
        table.light,
        table.start,
        np.asarray(draw, np.bool_),
        table.train_id,
        table.rgb,
        table.tex_offset,
        table.tex_size,
        table.atlas,
        np.ascontiguousarray(mvp, np.float64),
        np.ascontiguousarray(mvp32, np.float32),
        grid,
        grid.astype(np.float32),
        np.asarray(eye, np.float64),
        -float(near_tr),
        float(far_tr),
        float(ambient),
        float(diffuse),
        tone,
        packed,
        zbuf,
        depth,
    )


class Rasterizer:
    """Frames of one scene's meshes through one camera: sky, ray-cast ground, then the meshes.

    Args:
        table: the scene's meshes (:func:`build_mesh_table`).
        camera: the camera.
        ambient: Lambert ambient coefficient.
        diffuse: Lambert diffuse coefficient.
        tone: optional (256, 3) uint8 tone curve applied to the meshes' colours (the sky and the
            ground come toned already), or None.
    """

    def __init__(self, table: MeshTable, camera, ambient: float, diffuse: float, tone: np.ndarray | None) -> None:
        self.table = table
        self.camera = camera
        self._proj = camera.projection_matrix(tiny_renderer=True)
        self._ambient, self._diffuse = float(ambient), float(diffuse)
        ident = np.repeat(np.arange(256, dtype=np.uint8)[:, None], 3, axis=1)
        self._tone = np.ascontiguousarray(ident if tone is None else np.asarray(tone, np.uint8))

    def frame(self, pose, draw: np.ndarray, sky, band, want_depth: bool = True) -> tuple[np.ndarray, np.ndarray]:
        """One frame: ``(packed (H, W, 4) uint8, depth (H, W) float32 or (0, 0))``.

        Args:
            pose: the :class:`render.camera.CameraPose`.
            draw: (B,) bool, the bodies to draw.
            sky: packed sky of rows ``:band.row0`` (uint32 scalar or (row0, W), :class:`render.sky.Sky`).
            band: the ground of rows ``band.row0:`` (:class:`render.ground.GroundBand`).
            want_depth: also return the z-depth (0 for sky).
        """
        cam = self.camera
        h, w, r0 = cam.height, cam.width, band.row0
        packed = np.empty((h, w, 4), np.uint8)
        px = packed.view(np.uint32).reshape(h, w)
        px[:r0] = sky
        px[r0:] = band.packed.view(np.uint32).reshape(h - r0, w)
        n, f = cam.near, cam.far
        # The ground hides a fragment behind it (a part below z = 0), with a small tolerance so
        # that a wall's foot stays the wall: the ground's depth is the z-buffer's start value.
        hide = band.depth * (1 + 1e-4) + 1e-3
        zbuf = np.empty((h, w), np.float32)
        zbuf[:r0] = np.inf
        zbuf[r0:] = (((f + n) * hide - 2 * f * n) / (f - n))[:, None]
        depth = np.zeros((h, w), np.float32)
        depth[r0:] = band.depth.astype(np.float32)[:, None]
        mvp = view_projection(self._proj, pose.view_matrix())
        mvp32 = view_projection(self._proj, pose.view_matrix(), np.float32)
        eye = np.array([pose.x, pose.y, pose.height], np.float64)
        draw_meshes(
            self.table, draw, mvp, mvp32, eye, n, f, self._ambient, self._diffuse, self._tone, packed, zbuf, depth
        )
        return packed, depth if want_depth else np.zeros((0, 0), np.float32)
