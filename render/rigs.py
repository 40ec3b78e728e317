"""Camera rigs as data: one or more pinhole cameras at a height, pitch and yaw offset on a robot.

A :class:`Rig` is what a robot carries: its cameras (:class:`RigCamera`, each a
:class:`~render.camera.CameraSpec` plus a yaw offset from the robot's heading) at one
mounting height. :data:`RIGS` holds the presets that ``s3g rigs`` lists and
``s3g render --rig NAME`` renders; where a rig's frames go on disk is
:mod:`common.layout` (``lb3/`` for the ``nclt-*`` rigs, ``<rig>/`` for the others).

``nclt-ladybug`` holds Cam1–Cam5 of NCLT's Ladybug3, 72 degrees apart, all the same
sensor as Cam5 (portrait, half scale). Cam0 looks straight up at the sky and is left
out: it sees no facade to build a graph from (``s3g.datasets`` still loads a real NCLT
Cam0). The direction of the numbering (Cam1 72 degrees left of Cam5) is this
project's assumption; NCLT's ``cam_params`` extrinsics are the authority.

Example:
    >>> RIGS["nclt-ladybug"].camera_names
    ('Cam1', 'Cam2', 'Cam3', 'Cam4', 'Cam5')
    >>> get_rig("nclt-cam5").cameras[0].spec == CameraSpec()
    True
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

from common.layout import camera_name, rig_folder
from render.camera import NCLT_CAM5_FOCAL_HALF, CameraError, CameraSpec

__all__ = ["RigCamera", "Rig", "RIGS", "DEFAULT_RIG", "get_rig"]

DEFAULT_RIG = "nclt-cam5"


@dataclass(frozen=True)
class RigCamera:
    """One camera of a rig.

    Attributes:
        name: folder name of the camera, ``Cam<k>``.
        spec: intrinsics and mounting height / pitch (None: the session track's).
        yaw_offset: radians, counter-clockwise (left) of the robot's heading.
    """

    name: str
    spec: CameraSpec
    yaw_offset: float = 0.0

    def __post_init__(self) -> None:
        camera_name(self.name)
        if not (math.isfinite(self.yaw_offset) and -math.pi <= self.yaw_offset <= math.pi):
            raise CameraError(f"camera {self.name} yaw_offset: expected -pi..pi radians, got {self.yaw_offset}")


@dataclass(frozen=True)
class Rig:
    """A robot's cameras (one or more), all at one height.

    Attributes:
        name: preset name, e.g. ``"car-forward"``; also its folder (:func:`common.layout.rig_folder`).
        cameras: the cameras, distinct names.
        description: one line for ``s3g rigs``.
    """

    name: str
    cameras: tuple[RigCamera, ...]
    description: str = ""

    def __post_init__(self) -> None:
        try:
            rig_folder(self.name)
        except ValueError as exc:
            raise CameraError(str(exc)) from None
        if not self.cameras:
            raise CameraError(f"rig {self.name}: expected at least one camera")
        names = [c.name for c in self.cameras]
        if len(set(names)) != len(names):
            raise CameraError(f"rig {self.name}: camera names repeat ({', '.join(names)})")
        if len({c.spec.mount_height for c in self.cameras}) != 1:
            raise CameraError(f"rig {self.name}: cameras at different heights (one rig, one mounting height)")

    @property
    def folder(self) -> str:
        """The rig's folder under ``<kind>/<session>/``."""
        return rig_folder(self.name)

    @property
    def camera_names(self) -> tuple[str, ...]:
        """``Cam<k>`` of each camera."""
        return tuple(c.name for c in self.cameras)

    @property
    def height(self) -> float | None:
        """Mounting height above the ground, metres; None: the session track's (1.5 m with jitter)."""
        return self.cameras[0].spec.mount_height

    def with_overrides(
        self,
        size: tuple[int, int] | None = None,
        focal_px: float | None = None,
        height: float | None = None,
        pitch: float | None = None,
        far: float | None = None,
    ) -> Rig:
        """The rig with every camera changed alike (``s3g render --size/--focal/--height/--pitch/--far``).

        ``size`` keeps each camera's vertical field of view unless ``focal_px`` is given; ``pitch``
        is radians. None leaves a field as it is.
        """
        cams = []
        for c in self.cameras:
            s = c.spec
            w, h = size if size is not None else (s.width, s.height)
            f = focal_px if focal_px is not None else s.focal_px * h / s.height
            s = dataclasses.replace(
                s,
                width=w,
                height=h,
                focal_px=f,
                mount_height=s.mount_height if height is None else height,
                mount_pitch=s.mount_pitch if pitch is None else pitch,
                far=s.far if far is None else far,
            )
            cams.append(dataclasses.replace(c, spec=s))
        return dataclasses.replace(self, cameras=tuple(cams))


def _landscape(width: int, height: int, hfov_deg: float, mount_height: float, pitch_deg: float) -> CameraSpec:
    """A camera of ``hfov_deg`` horizontal field of view."""
    f = (width / 2) / math.tan(math.radians(hfov_deg) / 2)
    return CameraSpec(width, height, f, mount_height=mount_height, mount_pitch=math.radians(pitch_deg))


def _presets() -> dict[str, Rig]:
    cam5 = CameraSpec(616, 808, NCLT_CAM5_FOCAL_HALF)  # the track's height and pitch, like the Segway's Ladybug
    # Cam5 forward; Cam1, Cam2 72 and 144 deg left; Cam3, Cam4 144 and 72 deg right.
    yaw_deg = {1: 72.0, 2: 144.0, 3: -144.0, 4: -72.0, 5: 0.0}
    ladybug = tuple(RigCamera(f"Cam{k}", cam5, math.radians(yaw_deg[k])) for k in range(1, 6))
    rigs = [
        Rig("nclt-cam5", (RigCamera("Cam5", cam5),), "NCLT Segway, Ladybug3 Cam5 forward, half scale (the default)"),
        Rig("nclt-ladybug", ladybug, "NCLT Segway, Ladybug3 Cam1-Cam5, 72 deg apart (Cam0, looking up, left out)"),
        Rig(
            "car-forward",
            (RigCamera("Cam0", _landscape(960, 540, 90.0, 1.65, 0.0)),),
            "car roof camera, forward, landscape 16:9, 90 deg horizontal FoV",
        ),
        Rig(
            "ground-robot",
            (RigCamera("Cam0", _landscape(640, 480, 90.0, 0.4, 8.0)),),
            "small wheeled ground robot, forward, tilted 8 deg up",
        ),
        Rig(
            "legged",
            (RigCamera("Cam0", _landscape(640, 480, 70.0, 0.7, 5.0)),),
            "legged robot or handheld, RGB-D-like forward camera at 0.7 m, tilted 5 deg up",
        ),
    ]
    return {r.name: r for r in rigs}


#: The preset rigs by name.
RIGS: dict[str, Rig] = _presets()


def get_rig(name: str | None) -> Rig:
    """The preset named ``name`` (None: the default, ``nclt-cam5``).

    Raises:
        CameraError: an unknown name, listing the known ones.
    """
    name = DEFAULT_RIG if name is None else name
    if name not in RIGS:
        raise CameraError(f"rig: unknown name {name!r} (known: {', '.join(RIGS)})")
    return RIGS[name]
