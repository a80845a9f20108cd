"""Visual servoing of a wheeled mobile robot (WMR) on the four corners of a QR code, Hu & Xu (2020) VI.C.

## Description

A unicycle robot carries a forward-looking camera a little ahead of its wheel axle and must bring the
image of a QR code on a wall to the image it would see from a goal pose 0.5 m in front of the code.
An image-based visual servoing (IBVS) law drives the wheels: ``(v, omega) = -lambda pinv(L) e`` with the
interaction-matrix mixture ``L = beta L(s, Z) + (1 - beta) L(s*, Z*)`` (``aemadm_arena.envs.wmr.model``).
The agent's job is to pick ``beta`` at every control period. Depth ``Z`` is estimated from the code's
apparent size, as a real robot would.

``WMRServo-v0`` runs on the nominal simulator; ``WMRServoReal-v0`` on the perturbed plant that stands in
for the real robot (calibration error, pixel noise, latency, actuator saturation and dead band, wheel
slip; ``aemadm_arena.envs.wmr.plant.Perturbations``). Any object meeting the ``Plant`` protocol (a
hardware driver) can be passed as ``plant``; none ships with this package.

## Action Space

``Discrete(len(betas))``: the index of ``beta`` in ``betas`` (default ``(0.0, 0.25, 0.5, 0.75, 1.0)``).

## Observation Space

``obs_type="tabular"``: ``Discrete(72)``, ``(error_bin * 3 + border_bin) * 3 + side_bin``:

- ``error_bin`` (8): the mean distance in pixels between current and desired corners, with edges
  5, 10, 20, 40, 80, 120, 160;
- ``border_bin`` (3): the smallest distance of a corner to the image border: under 25 px, under 75 px, more;
- ``side_bin`` (3): where the corners' centroid is relative to the desired one horizontally: more than
  20 px left, within 20 px, more than 20 px right.

``obs_type="vector"``: float32 ``Box(18)``: the four corners' errors ``(u - u*, v - v*)`` divided by the
image width and height (8), the corners in ``[-1, 1]`` image coordinates (8), the smallest border distance
divided by half the image height (1), and 1 if the features were lost (1).

## Rewards

The sum of the paper's three sub-task rewards, which also arrive in ``info["reward_components"]``:
``"reach_goal"`` +100 on convergence, else -2 (Eq 29); ``"keep_features"`` -100 when a corner leaves
the image, else +2 (Eq 30); ``"reach_faster"`` ``-100 mean_j |F_j - F_j*| / sqrt(col^2 + row^2)`` with
pixel distances (Eq 31).

## Starting State

A seeded random pose 1.2 to 2.0 m from the wall, up to 0.15 m to the side and 12 degrees off, from which
all four corners are visible; or ``options={"pose": (x, y, theta)}`` (a pose that does not see the whole
code raises ``ValueError``).

## Episode End

Terminated on convergence (mean corner error under ``converged_px``, 5 px) or when a corner leaves the
image (or the code gets behind the camera). Truncated after ``max_steps`` control periods (400).

## Arguments

```python
import gymnasium as gym
import aemadm_arena
sim = gym.make("aemadm_arena/WMRServo-v0", obs_type="tabular", gain=1.5)
real = gym.make("aemadm_arena/WMRServoReal-v0", pixel_noise_px=1.0, latency_frames=2)
```

``plant`` (``"nominal"``, ``"real"`` or a ``Plant``), ``obs_type``, ``gain`` (lambda, default 1.5 from
Table 3), ``betas``, ``converged_px``, ``max_steps``, ``render_mode`` (``"rgb_array"`` or ``"human"``),
and with ``plant="real"`` any field of ``Perturbations`` by name.

## Version History

- v0: initial version.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from aemadm_arena._validate import as_float_array, choice, env_seed, in_range, integer, positive
from aemadm_arena.envs.wmr.model import Camera, Geometry, depth_from_size, ibvs_command, interaction_matrix, project
from aemadm_arena.envs.wmr.plant import FeatureReading, NominalPlant, Perturbations, PerturbedPlant, Plant
from aemadm_arena.errors import ArgumentTypeError, ArgumentValueError

__all__ = ["DEFAULT_BETAS", "WMRServoEnv", "observation_bins"]

DEFAULT_BETAS = (0.0, 0.25, 0.5, 0.75, 1.0)
ERROR_EDGES_PX = (5.0, 10.0, 20.0, 40.0, 80.0, 120.0, 160.0)
BORDER_EDGES_PX = (25.0, 75.0)
SIDE_PX = 20.0
N_TABULAR = (len(ERROR_EDGES_PX) + 1) * (len(BORDER_EDGES_PX) + 1) * 3
VECTOR_SIZE = 18


def border_distance(pixels: np.ndarray, camera: Camera) -> float:
    """The smallest distance in pixels of a corner to the image border."""
    u, v = pixels[:, 0], pixels[:, 1]
    return float(min(u.min(), v.min(), camera.width - u.max(), camera.height - v.max()))


def observation_bins(pixels: np.ndarray, desired: np.ndarray, camera: Camera) -> tuple[int, int, int]:
    """``(error_bin, border_bin, side_bin)`` of the tabular observation."""
    error = float(np.linalg.norm(pixels - desired, axis=1).mean())
    border = border_distance(pixels, camera)
    side = float(pixels[:, 0].mean() - desired[:, 0].mean())
    side_bin = 0 if side < -SIDE_PX else (2 if side > SIDE_PX else 1)
    return (
        int(np.searchsorted(ERROR_EDGES_PX, error, side="right")),
        int(np.searchsorted(BORDER_EDGES_PX, border, side="right")),
        side_bin,
    )


class WMRServoEnv(gym.Env[Any, Any]):
    """IBVS of a WMR with the mixture parameter beta as the action (see the module docstring)."""

    metadata = {"render_modes": ["human", "rgb_array"], "render_fps": 25}  # noqa: RUF012 - declared on gym.Env

    def __init__(
        self,
        plant: str | Plant = "nominal",
        obs_type: str = "tabular",
        gain: float = 1.5,
        betas: Sequence[float] = DEFAULT_BETAS,
        converged_px: float = 5.0,
        max_steps: int = 400,
        render_mode: str | None = None,
        **perturbation_sizes: Any,
    ) -> None:
        self.plant = self._make_plant(plant, perturbation_sizes)
        self.obs_type = choice(obs_type, "obs_type", ("tabular", "vector"))
        self.gain = positive(gain, "gain")
        betas_array = as_float_array(betas, "betas", ndim=1)
        if np.any((betas_array < 0) | (betas_array > 1)):
            raise ArgumentValueError(f"betas must lie in [0, 1]; got {betas_array.tolist()}")
        self.betas = tuple(betas_array.tolist())
        self.converged_px = in_range(converged_px, "converged_px", 0.0, 100.0, low_open=True)
        self.max_steps = integer(max_steps, "max_steps", minimum=1)
        if render_mode is not None:
            choice(render_mode, "render_mode", self.metadata["render_modes"])
        self.render_mode = render_mode
        self.action_space = spaces.Discrete(len(self.betas))
        if self.obs_type == "tabular":
            self.observation_space: spaces.Space[Any] = spaces.Discrete(N_TABULAR)
        else:
            self.observation_space = spaces.Box(-np.inf, np.inf, (VECTOR_SIZE,), np.float32)
        geometry = getattr(self.plant, "geometry", None) or Geometry()  # a driver may not expose one
        self.geometry = geometry
        normalized, depth = project(geometry.goal_pose(), geometry)
        self.desired_normalized = normalized
        self.desired_pixels = self.plant.camera.to_pixels(normalized)
        self.l_desired = interaction_matrix(normalized, depth, geometry.camera_offset)
        self.steps = 0
        self.reading: FeatureReading | None = None
        self._done = False
        self.history: list[np.ndarray] = []
        self.poses: list[Any] = []
        self._renderer: Any = None

    @staticmethod
    def _make_plant(plant: str | Plant, sizes: dict[str, Any]) -> Plant:
        names = [f.name for f in dataclasses.fields(Perturbations)]
        unknown = sorted(set(sizes) - set(names))
        if unknown:
            raise ArgumentTypeError(f"unknown argument(s) {unknown}; perturbation sizes are {names}")
        if plant == "real":
            return PerturbedPlant(perturbations=Perturbations(**sizes))
        if sizes:
            raise ArgumentValueError(f"perturbation sizes {sorted(sizes)} need plant='real'")
        if plant == "nominal":
            return NominalPlant()
        if isinstance(plant, Plant):
            return plant
        raise ArgumentValueError(
            f"plant must be 'nominal', 'real' or a Plant (see aemadm_arena.envs.wmr.plant); got {plant!r}"
        )

    # -- gym API ---------------------------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None) -> tuple[Any, dict[str, Any]]:
        super().reset(seed=env_seed(seed))
        self._done = False
        pose = None if options is None else options.get("pose")
        if pose is not None:
            if not hasattr(self.plant, "pose"):
                raise ArgumentValueError("options['pose'] needs a simulated plant")
            self.plant.reset(self.np_random, pose=_pose(pose))  # type: ignore[call-arg]
        else:
            self.plant.reset(self.np_random)
        self.reading = self.plant.read_features()
        if not self.reading.visible:
            given = f"options['pose'] {pose!r}" if pose is not None else "the plant's start pose"
            raise ArgumentValueError(f"{given} does not see all four corners of the target")
        self.steps = 0
        self.history = [self.reading.pixels.copy()]
        self.poses = [self.plant.pose] if hasattr(self.plant, "pose") else []
        error = self.feature_error(self.reading)
        info = self._info(self._zero_components(), error, 0.0, 0.0, float("nan"), converged=False, lost=False)
        if self.render_mode == "human":
            self.render()
        return self._observe(self.reading, lost=False), info

    def step(self, action: int) -> tuple[Any, float, bool, bool, dict[str, Any]]:
        if self.reading is None:
            raise RuntimeError("step() called before reset()")
        if self._done:
            raise RuntimeError("step() called after the episode ended (terminated or truncated); call reset() first")
        if isinstance(action, np.ndarray) and action.shape == ():
            action = action.item()
        if isinstance(action, bool) or not isinstance(action, (int, np.integer)) or not 0 <= action < len(self.betas):
            raise ArgumentValueError(
                f"action must be an int in [0, {len(self.betas)}) (an index into betas); got {action!r}"
            )
        beta = self.betas[int(action)]
        v, omega = self.command(self.reading, beta)
        self.plant.send_velocity(v, omega)
        self.plant.step_clock()
        self.steps += 1
        if hasattr(self.plant, "pose"):
            self.poses.append(self.plant.pose)
        reading = self.plant.read_features()
        lost = not reading.visible
        if not lost:
            self.reading = reading
            self.history.append(reading.pixels.copy())
        error = self.feature_error(self.reading)
        converged = not lost and error < self.converged_px
        components = {
            "reach_goal": 100.0 if converged else -2.0,
            "keep_features": -100.0 if lost else 2.0,
            "reach_faster": -100.0 * error / self.plant.camera.diagonal,
        }
        truncated = self.steps >= self.max_steps and not (converged or lost)
        info = self._info(components, error, v, omega, beta, converged=converged, lost=lost)
        if self.render_mode == "human":
            self.render()
        self._done = converged or lost or truncated
        return self._observe(self.reading, lost), float(sum(components.values())), converged or lost, truncated, info

    # -- control ---------------------------------------------------------------------------------
    def command(self, reading: FeatureReading, beta: float) -> tuple[float, float]:
        """The IBVS command for ``beta``, saturated to the plant's limits; (0, 0) on degenerate geometry."""
        camera, g = self.plant.camera, self.geometry
        try:
            depth = depth_from_size(reading.pixels, camera, g.target_size)
        except ValueError:
            return 0.0, 0.0
        normalized = camera.to_normalized(reading.pixels)
        l_current = interaction_matrix(normalized, np.full(4, depth), g.camera_offset)
        error = (normalized - self.desired_normalized).ravel()
        v, omega = ibvs_command(error, l_current, self.l_desired, beta, self.gain)
        return max(-self.plant.v_max, min(self.plant.v_max, v)), max(
            -self.plant.omega_max, min(self.plant.omega_max, omega)
        )

    def feature_error(self, reading: FeatureReading) -> float:
        """Mean distance in pixels between the current and the desired corners."""
        return float(np.linalg.norm(reading.pixels - self.desired_pixels, axis=1).mean())

    # -- observations and infos ------------------------------------------------------------------
    def _observe(self, reading: FeatureReading, lost: bool) -> Any:
        camera, pixels = self.plant.camera, reading.pixels
        if self.obs_type == "tabular":
            e, b, side = observation_bins(pixels, self.desired_pixels, camera)
            if lost:
                b = 0
            return np.int64((e * (len(BORDER_EDGES_PX) + 1) + b) * 3 + side)
        scale = np.array([camera.width, camera.height])
        return np.concatenate(
            [
                ((pixels - self.desired_pixels) / scale).ravel(),
                (2 * pixels / scale - 1).ravel(),
                [border_distance(pixels, camera) / (camera.height / 2), float(lost)],
            ]
        ).astype(np.float32)

    @staticmethod
    def _zero_components() -> dict[str, float]:
        return {"reach_goal": 0.0, "keep_features": 0.0, "reach_faster": 0.0}

    def _info(
        self,
        components: dict[str, float],
        error: float,
        v: float,
        omega: float,
        beta: float,
        *,
        converged: bool,
        lost: bool,
    ) -> dict[str, Any]:
        assert self.reading is not None
        return {
            "reward_components": components,
            "feature_error_px": error,
            "pixels": self.reading.pixels.copy(),
            "v": v,
            "omega": omega,
            "beta": beta,
            "converged": converged,
            "lost": lost,
            "time": self.reading.timestamp,
        }

    # -- rendering -------------------------------------------------------------------------------
    def render(self) -> np.ndarray | None:
        if self.render_mode is None:
            return None
        if self.reading is None:
            raise RuntimeError("render() called before reset()")
        if self._renderer is None:
            from aemadm_arena.envs.wmr.render import Renderer

            self._renderer = Renderer(self.plant.camera, self.geometry, self.render_mode, self.metadata["render_fps"])
        return self._renderer.draw(self.history, self.desired_pixels, self.poses, self.steps)

    def close(self) -> None:
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None


def _pose(pose: Any) -> tuple[float, float, float]:
    """``options["pose"]`` as three finite floats ``(x, y, theta)``, or a ValueError naming what was given."""
    try:
        values = tuple(float(v) for v in pose)
    except (TypeError, ValueError):
        values = ()
    if len(values) != 3 or not all(np.isfinite(values)) or any(isinstance(v, bool) for v in pose):
        raise ArgumentValueError(
            f"options['pose'] must be three finite numbers (x, y, theta) in m, m, rad; got {pose!r}"
        )
    return values
