"""The hardware seam: the :class:`Plant` protocol the WMR env runs on, and the two simulated plants.

A plant is what sits between the controller and the world: it reports the four image features with a
timestamp, takes a velocity command, and advances the clock by one control period. The env never looks
behind this interface except to draw the top view when a plant offers ``pose``.

**No hardware driver ships with this package.** To drive a real robot, implement :class:`Plant`:

1. ``camera`` and ``dt``: the intrinsics the controller should assume (from your calibration) and the
   control period in seconds.
2. ``reset(rng)``: bring the robot to a start pose (by hand or by a routine) and wait until the QR code's
   four corners are detected; ``rng`` is the env's generator, for drivers that randomise anything.
3. ``read_features()``: the latest detection: a ``(4, 2)`` float array of pixel coordinates in the order
   top-left, top-right, bottom-right, bottom-left, the capture timestamp in seconds, and whether all four
   corners were found (``visible``).
4. ``send_velocity(v, omega)``: forward speed (m/s) and yaw rate (rad/s, anticlockwise), already
   saturated by the env to the plant's ``v_max``/``omega_max``.
5. ``step_clock()``: block until the next control period (a real driver sleeps or waits for the next
   camera frame; a simulator integrates the kinematics over ``dt``).

Then pass it as ``gym.make("aemadm_arena/WMRServo-v0", plant=MyRobotPlant(...))``.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np
from numpy.typing import NDArray

from aemadm_arena._validate import in_range, integer
from aemadm_arena.envs.wmr.model import Camera, Geometry, project
from aemadm_arena.errors import ArgumentValueError

__all__ = ["FeatureReading", "NominalPlant", "Perturbations", "PerturbedPlant", "Plant", "StartRegion"]


@dataclass(frozen=True)
class FeatureReading:
    pixels: NDArray[np.float64]  # (4, 2)
    timestamp: float
    visible: bool


@runtime_checkable
class Plant(Protocol):
    camera: Camera
    dt: float
    v_max: float
    omega_max: float

    def reset(self, rng: np.random.Generator) -> None: ...

    def read_features(self) -> FeatureReading: ...

    def send_velocity(self, v: float, omega: float) -> None: ...

    def step_clock(self) -> None: ...


@dataclass(frozen=True)
class StartRegion:
    """Where random start poses are drawn: distance of the camera to the wall, lateral offset, heading."""

    distance: tuple[float, float] = (1.2, 2.0)
    lateral: tuple[float, float] = (-0.15, 0.15)
    heading_deg: tuple[float, float] = (-12.0, 12.0)


class NominalPlant:
    """The simulator: exact kinematics, exact camera, rated actuator limits, no noise or delay."""

    def __init__(
        self,
        camera: Camera | None = None,
        geometry: Geometry | None = None,
        *,
        dt: float = 0.04,
        v_max: float = 0.5,
        omega_max: float = 2.0,
        start: StartRegion | None = None,
    ) -> None:
        self.camera = camera or Camera()
        self.geometry = geometry or Geometry()
        self.dt = in_range(dt, "dt", 0.0, 1.0, low_open=True)
        self.v_max = in_range(v_max, "v_max", 0.0, 10.0, low_open=True)
        self.omega_max = in_range(omega_max, "omega_max", 0.0, 20.0, low_open=True)
        self.start = start or StartRegion()
        self.pose = self.geometry.goal_pose()
        self.time = 0.0
        self._command = (0.0, 0.0)

    # -- what the true camera sees (the perturbed plant swaps in its own camera) -------------------
    def _true_camera(self) -> Camera:
        return self.camera

    def _observe_now(self) -> FeatureReading:
        normalized, depth = project(self.pose, self.geometry)
        if np.any(depth <= 0):
            return FeatureReading(np.full((4, 2), np.nan), self.time, False)
        pixels = self._true_camera().to_pixels(normalized)
        return FeatureReading(pixels, self.time, self._true_camera().inside(pixels))

    def reset(self, rng: np.random.Generator, pose: tuple[float, float, float] | None = None) -> None:
        """A start pose from ``start`` (or the given one) with all four corners in the image."""
        self.time, self._command = 0.0, (0.0, 0.0)
        if pose is not None:
            self.pose = tuple(float(p) for p in pose)  # type: ignore[assignment]
            if not self._observe_now().visible:
                raise ArgumentValueError(f"start pose {pose} does not see all four corners of the target (or Z <= 0)")
            return
        g, region = self.geometry, self.start
        for _ in range(1000):
            distance = rng.uniform(*region.distance)
            lateral = rng.uniform(*region.lateral)
            theta = math.radians(rng.uniform(*region.heading_deg))
            cam_x = g.wall_x - distance
            self.pose = (
                cam_x - g.camera_offset * math.cos(theta),
                g.target_y + lateral - g.camera_offset * math.sin(theta),
                theta,
            )
            if self._observe_now().visible:
                return
        raise ArgumentValueError(f"no start pose in {region} sees the whole target")

    def read_features(self) -> FeatureReading:
        return self._observe_now()

    def send_velocity(self, v: float, omega: float) -> None:
        self._command = (v, omega)

    def _executed(self) -> tuple[float, float]:
        return self._command

    def step_clock(self) -> None:
        v, omega = self._executed()
        x, y, theta = self.pose
        # exact integration of the unicycle over dt for constant (v, omega)
        if abs(omega) < 1e-9:
            x, y = x + v * self.dt * math.cos(theta), y + v * self.dt * math.sin(theta)
        else:
            new_theta = theta + omega * self.dt
            x += v / omega * (math.sin(new_theta) - math.sin(theta))
            y -= v / omega * (math.cos(new_theta) - math.cos(theta))
            theta = new_theta
        self.pose = (x, y, (theta + math.pi) % (2 * math.pi) - math.pi)
        self.time += self.dt


@dataclass(frozen=True)
class Perturbations:
    """Sizes of the "real" plant's departures from the simulator, each drawn per episode where random.

    - ``focal_error``: true fx and fy are the nominal ones times one factor ``1 + U(-e, e)`` (0 to 0.3).
    - ``principal_offset_px``: true u0, v0 shifted by ``U(-o, o)`` pixels each (0 to 50).
    - ``pixel_noise_px``: standard deviation of Gaussian noise on every corner coordinate (0 to 10).
    - ``latency_frames``: the controller sees features this many periods old (0 to 10).
    - ``v_max``, ``omega_max``: actuator saturation (m/s, rad/s).
    - ``v_deadband``, ``omega_deadband``: commands smaller than these do not move the wheels.
    - ``slip``: executed speeds are the commanded ones times ``U(1 - slip, 1)``, drawn per episode (0 to 0.5).
    """

    focal_error: float = 0.03
    principal_offset_px: float = 3.0
    pixel_noise_px: float = 0.5
    latency_frames: int = 1
    v_max: float = 0.3
    omega_max: float = 1.0
    v_deadband: float = 0.003
    omega_deadband: float = 0.006
    slip: float = 0.1

    def __post_init__(self) -> None:
        in_range(self.focal_error, "focal_error", 0.0, 0.3)
        in_range(self.principal_offset_px, "principal_offset_px", 0.0, 50.0)
        in_range(self.pixel_noise_px, "pixel_noise_px", 0.0, 10.0)
        latency = integer(self.latency_frames, "latency_frames", minimum=0)
        if latency > 10:
            raise ArgumentValueError(f"latency_frames must be an int in [0, 10]; got {latency}")
        in_range(self.v_max, "v_max", 0.0, 10.0, low_open=True)
        in_range(self.omega_max, "omega_max", 0.0, 20.0, low_open=True)
        in_range(self.v_deadband, "v_deadband", 0.0, self.v_max)
        in_range(self.omega_deadband, "omega_deadband", 0.0, self.omega_max)
        in_range(self.slip, "slip", 0.0, 0.5)


class PerturbedPlant(NominalPlant):
    """The stand-in for the real robot: calibration error, pixel noise, latency, saturation, dead band, slip."""

    def __init__(
        self,
        camera: Camera | None = None,
        geometry: Geometry | None = None,
        *,
        dt: float = 0.04,
        perturbations: Perturbations | None = None,
        start: StartRegion | None = None,
    ) -> None:
        self.perturbations = p = perturbations or Perturbations()
        super().__init__(camera, geometry, dt=dt, v_max=p.v_max, omega_max=p.omega_max, start=start)
        self._true = self.camera
        self._slip = (1.0, 1.0)
        self._noise_rng = np.random.default_rng(0)
        self._queue: deque[FeatureReading] = deque()

    def _true_camera(self) -> Camera:
        return self._true

    def reset(self, rng: np.random.Generator, pose: tuple[float, float, float] | None = None) -> None:
        p, c = self.perturbations, self.camera
        scale = 1 + rng.uniform(-p.focal_error, p.focal_error)
        self._true = Camera(
            fx=c.fx * scale,
            fy=c.fy * scale,
            u0=c.u0 + rng.uniform(-p.principal_offset_px, p.principal_offset_px),
            v0=c.v0 + rng.uniform(-p.principal_offset_px, p.principal_offset_px),
            width=c.width,
            height=c.height,
        )
        self._slip = (rng.uniform(1 - p.slip, 1.0), rng.uniform(1 - p.slip, 1.0))
        self._noise_rng = np.random.default_rng(rng.integers(2**63))
        super().reset(rng, pose)
        self._queue = deque([self._noisy(self._observe_now())] * (p.latency_frames + 1), maxlen=p.latency_frames + 1)

    def _noisy(self, reading: FeatureReading) -> FeatureReading:
        if not reading.visible or self.perturbations.pixel_noise_px == 0:
            return reading
        pixels = reading.pixels + self._noise_rng.normal(0.0, self.perturbations.pixel_noise_px, reading.pixels.shape)
        return FeatureReading(pixels, reading.timestamp, self._true.inside(pixels))

    def read_features(self) -> FeatureReading:
        return self._queue[0]

    def _executed(self) -> tuple[float, float]:
        p = self.perturbations
        v, omega = self._command
        v = 0.0 if abs(v) < p.v_deadband else v * self._slip[0]
        omega = 0.0 if abs(omega) < p.omega_deadband else omega * self._slip[1]
        return v, omega

    def step_clock(self) -> None:
        super().step_clock()
        self._queue.append(self._noisy(self._observe_now()))
