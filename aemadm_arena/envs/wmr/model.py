"""The WMR visual-servoing model: pinhole camera, QR target, unicycle with an offset camera, IBVS.

Frames. World: X towards the wall, Y to the left, Z up; the robot's pose is ``(x, y, theta)`` with
``theta`` anticlockwise from X. The camera sits ``camera_offset`` metres ahead of the wheel axle at height
``camera_height``, looking along the robot's heading; camera frame: x right, y down, z along the optical
axis. A point at camera coordinates ``(X, Y, Z)`` has normalised coordinates ``(X / Z, Y / Z)`` and pixel
coordinates ``(u0 + fx X / Z, v0 + fy Y / Z)``.

Kinematics. With forward speed ``v`` and yaw rate ``omega`` the camera's twist in its own frame is
``v_c = (-d omega, 0, v, 0, -omega, 0)`` (d the camera offset), so for a point feature with normalised
coordinates ``(x, y)`` at depth ``Z`` the interaction matrix reduced to the robot's two inputs is

    [x_dot]   [x / Z   d / Z + 1 + x^2] [v    ]
    [y_dot] = [y / Z   x y            ] [omega]

(the classic 2 x 6 point interaction matrix times the 6 x 2 map from ``(v, omega)`` to ``v_c``).

Control. IBVS: ``(v, omega) = -lambda pinv(L) e`` with ``e = s - s*`` over the four corners (normalised
coordinates) and the mixture ``L = beta L(s, Z) + (1 - beta) L(s*, Z*)``. ``pinv`` drops singular
values below ``rcond`` times the largest, and a non-finite result gives a zero command, so a singular or
ill-conditioned matrix never yields NaN or infinite commands.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from aemadm_arena.errors import ArgumentValueError

__all__ = ["Camera", "Geometry", "depth_from_size", "ibvs_command", "interaction_matrix", "project"]


@dataclass(frozen=True)
class Camera:
    """Pinhole intrinsics (pixels) and image size."""

    fx: float = 600.0
    fy: float = 600.0
    u0: float = 320.0
    v0: float = 240.0
    width: int = 640
    height: int = 480

    def __post_init__(self) -> None:
        if not (self.fx > 0 and self.fy > 0):
            raise ArgumentValueError(f"fx and fy must be > 0; got {self.fx}, {self.fy}")
        if self.width < 2 or self.height < 2:
            raise ArgumentValueError(f"width and height must be >= 2 pixels; got {self.width} x {self.height}")

    @property
    def diagonal(self) -> float:
        return math.hypot(self.width, self.height)

    def to_pixels(self, normalized: NDArray[np.float64]) -> NDArray[np.float64]:
        """``(..., 2)`` normalised coordinates to pixels."""
        return np.stack([self.u0 + self.fx * normalized[..., 0], self.v0 + self.fy * normalized[..., 1]], axis=-1)

    def to_normalized(self, pixels: NDArray[np.float64]) -> NDArray[np.float64]:
        return np.stack([(pixels[..., 0] - self.u0) / self.fx, (pixels[..., 1] - self.v0) / self.fy], axis=-1)

    def inside(self, pixels: NDArray[np.float64]) -> bool:
        """Every point strictly inside the image."""
        u, v = pixels[..., 0], pixels[..., 1]
        return bool(np.all((u >= 0) & (u < self.width) & (v >= 0) & (v < self.height)))


@dataclass(frozen=True)
class Geometry:
    """The robot's camera mount and the QR target on the wall (metres)."""

    camera_offset: float = 0.10  # ahead of the wheel axle
    camera_height: float = 0.30
    wall_x: float = 2.5  # the wall is the plane X = wall_x
    target_y: float = 0.0  # the QR code's centre on the wall
    target_size: float = 0.20  # side of the QR code
    goal_distance: float = 0.50  # camera-to-wall distance at the desired pose, facing the target

    def corners(self) -> NDArray[np.float64]:
        """The QR code's corners in the world (4 x 3): top-left, top-right, bottom-right, bottom-left as seen."""
        h, s, x, y = self.camera_height, self.target_size / 2, self.wall_x, self.target_y
        return np.array([[x, y + s, h + s], [x, y - s, h + s], [x, y - s, h - s], [x, y + s, h - s]])

    def goal_pose(self) -> tuple[float, float, float]:
        """The robot pose whose camera faces the target's centre from ``goal_distance``."""
        return (self.wall_x - self.goal_distance - self.camera_offset, self.target_y, 0.0)


def camera_points(pose: tuple[float, float, float], geometry: Geometry) -> NDArray[np.float64]:
    """The target's corners in the camera frame (4 x 3) for robot ``pose``."""
    x, y, theta = pose
    c, s = math.cos(theta), math.sin(theta)
    centre = np.array([x + geometry.camera_offset * c, y + geometry.camera_offset * s, geometry.camera_height])
    rel = geometry.corners() - centre
    return np.stack([rel @ (s, -c, 0.0), rel @ (0.0, 0.0, -1.0), rel @ (c, s, 0.0)], axis=-1)


def project(pose: tuple[float, float, float], geometry: Geometry) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Normalised coordinates (4 x 2) and depths (4,) of the corners; depths <= 0 mean behind the camera."""
    points = camera_points(pose, geometry)
    depth = points[:, 2]
    with np.errstate(divide="ignore", invalid="ignore"):
        normalized = points[:, :2] / depth[:, None]
    return normalized, depth


def interaction_matrix(
    normalized: NDArray[np.float64], depth: NDArray[np.float64], camera_offset: float
) -> NDArray[np.float64]:
    """The (2N x 2) interaction matrix of N point features reduced to ``(v, omega)``."""
    x, y = normalized[:, 0], normalized[:, 1]
    inv_z = 1.0 / depth
    rows = np.empty((2 * len(x), 2))
    rows[0::2, 0] = x * inv_z
    rows[0::2, 1] = camera_offset * inv_z + 1.0 + x * x
    rows[1::2, 0] = y * inv_z
    rows[1::2, 1] = x * y
    return rows


def depth_from_size(pixels: NDArray[np.float64], camera: Camera, target_size: float) -> float:
    """Depth of a fronto-parallel square of side ``target_size`` from its mean side length in pixels."""
    sides = np.linalg.norm(np.roll(pixels, -1, axis=0) - pixels, axis=1)
    mean_side = float(sides.mean())
    if not math.isfinite(mean_side) or mean_side <= 1e-9:
        raise ArgumentValueError("the target's corners coincide: no depth can be estimated")
    return 0.5 * (camera.fx + camera.fy) * target_size / mean_side


def ibvs_command(
    error: NDArray[np.float64],
    l_current: NDArray[np.float64],
    l_desired: NDArray[np.float64],
    beta: float,
    gain: float,
    rcond: float = 1e-6,
) -> tuple[float, float]:
    """``(v, omega) = -gain pinv(beta L(s, Z) + (1 - beta) L(s*, Z*)) e``, finite whatever the matrices."""
    mixture = beta * l_current + (1.0 - beta) * l_desired
    if not np.all(np.isfinite(mixture)) or not np.all(np.isfinite(error)):
        return 0.0, 0.0
    command = -gain * (np.linalg.pinv(mixture, rcond=rcond) @ error)
    if not np.all(np.isfinite(command)):
        return 0.0, 0.0
    return float(command[0]), float(command[1])
