"""Place classes: a grid partition of the workspace.

The default partition is 10×10 cells over the bounding box of the training
poses. Classes are the *raw* cell indices ``c = ix * ny + iy`` (``ix`` along x,
north; ``iy`` along y, east), so every session classified with one grid has the
same number of classes ``C = nx * ny``; cells that the training route never
visits simply never occur as labels. Poses outside the bounding box clip to the
border cells, so a test session that strays a little still gets a class.

The grid is saved with a model (:meth:`PlaceGrid.to_dict`) so that test sessions
use the training partition.

Example:
    >>> import numpy as np
    >>> g = PlaceGrid.from_poses(np.array([[0.0, 0.0], [10.0, 20.0]]))
    >>> g.classify(np.array([[0.0, 0.0], [10.0, 20.0], [5.5, 1.0], [-3.0, 99.0]])).tolist()
    [0, 99, 50, 9]
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from s3g.errors import ModelError

__all__ = ["PlaceGrid", "MAX_GRID_CELLS"]

#: Largest place grid (nx * ny cells): each cell is a class of every classifier.
MAX_GRID_CELLS = 10_000


@dataclass(frozen=True)
class PlaceGrid:
    """An ``nx × ny`` grid over ``[x_min, x_max] × [y_min, y_max]`` (metres).

    Attributes:
        x_min, x_max: extent along x (north), metres; ``x_max >= x_min``.
        y_min, y_max: extent along y (east), metres; ``y_max >= y_min``.
        nx, ny: number of cells along x and y (>= 1).
    """

    x_min: float
    x_max: float
    y_min: float
    y_max: float
    nx: int = 10
    ny: int = 10

    def __post_init__(self) -> None:
        vals = (self.x_min, self.x_max, self.y_min, self.y_max)
        if not all(np.isfinite(v) for v in vals):
            raise ValueError(f"PlaceGrid: extent must be finite, got {vals}")
        if self.x_max < self.x_min or self.y_max < self.y_min:
            raise ValueError(f"PlaceGrid: empty extent x=[{self.x_min}, {self.x_max}] y=[{self.y_min}, {self.y_max}]")
        if int(self.nx) != self.nx or int(self.ny) != self.ny or self.nx < 1 or self.ny < 1:
            raise ValueError(f"PlaceGrid: nx, ny must be integers >= 1, got {self.nx}, {self.ny}")
        if self.nx * self.ny > MAX_GRID_CELLS:
            raise ValueError(f"PlaceGrid: grid {self.nx}x{self.ny} exceeds the limit of {MAX_GRID_CELLS} cells")

    @classmethod
    def from_poses(cls, xy: np.ndarray, nx: int = 10, ny: int = 10) -> PlaceGrid:
        """The grid over the bounding box of poses.

        Args:
            xy: (N, >=2) float poses; columns 0 and 1 are x and y in metres.
            nx, ny: cells along x and y.
        """
        xy = np.asarray(xy, dtype=np.float64)
        if xy.ndim != 2 or xy.shape[0] == 0 or xy.shape[1] < 2:
            raise ValueError(f"PlaceGrid.from_poses: expected (N>=1, >=2) poses, got shape {xy.shape}")
        lo, hi = xy[:, :2].min(axis=0), xy[:, :2].max(axis=0)
        return cls(float(lo[0]), float(hi[0]), float(lo[1]), float(hi[1]), int(nx), int(ny))

    @property
    def num_classes(self) -> int:
        """C = nx * ny."""
        return self.nx * self.ny

    def _axis(self, v: np.ndarray, lo: float, hi: float, n: int) -> np.ndarray:
        span = hi - lo
        if span <= 0:
            return np.zeros(v.shape, dtype=np.int64)
        # Half-open cells [lo + k*w, lo + (k+1)*w); the top edge belongs to the last cell.
        return np.clip(np.floor((v - lo) / span * n), 0, n - 1).astype(np.int64)

    def cell(self, xy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(ix, iy): (N,) int64 cell coordinates of (N, >=2) poses, clipped to the grid."""
        xy = np.asarray(xy, dtype=np.float64).reshape(-1, np.shape(xy)[-1])
        return self._axis(xy[:, 0], self.x_min, self.x_max, self.nx), self._axis(
            xy[:, 1], self.y_min, self.y_max, self.ny
        )

    def classify(self, xy: np.ndarray) -> np.ndarray:
        """(N,) int64 class ``ix * ny + iy`` of (N, >=2) poses (x, y metres)."""
        xy = np.asarray(xy, dtype=np.float64)
        if xy.ndim != 2 or xy.shape[1] < 2:
            raise ValueError(f"PlaceGrid.classify: expected (N, >=2) poses, got shape {xy.shape}")
        if not np.all(np.isfinite(xy[:, :2])):
            raise ValueError("PlaceGrid.classify: poses hold NaN or inf")
        ix, iy = self.cell(xy)
        return ix * self.ny + iy

    def centers(self) -> np.ndarray:
        """(C, 2) float64 cell centres (x, y) in metres, indexed by class."""
        wx = (self.x_max - self.x_min) / self.nx
        wy = (self.y_max - self.y_min) / self.ny
        ix, iy = np.divmod(np.arange(self.num_classes), self.ny)
        return np.stack([self.x_min + (ix + 0.5) * wx, self.y_min + (iy + 0.5) * wy], axis=1)

    def to_dict(self) -> dict:
        """JSON-ready dict; inverse of :meth:`from_dict`."""
        return asdict(self)

    @classmethod
    def from_dict(cls, d: dict) -> PlaceGrid:
        """Rebuild a grid saved by :meth:`to_dict`.

        Raises:
            ModelError: missing or malformed fields.
        """
        try:
            return cls(
                float(d["x_min"]),
                float(d["x_max"]),
                float(d["y_min"]),
                float(d["y_max"]),
                int(d["nx"]),
                int(d["ny"]),
            )
        except (KeyError, TypeError, ValueError) as exc:
            raise ModelError(f"place grid config: invalid or missing field ({exc}) in {d!r}") from None
