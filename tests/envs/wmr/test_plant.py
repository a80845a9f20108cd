import math

import numpy as np
import pytest

from aemadm_arena.envs.wmr.plant import NominalPlant, Perturbations, PerturbedPlant, Plant, StartRegion


def test_both_plants_meet_the_protocol():
    assert isinstance(NominalPlant(), Plant) and isinstance(PerturbedPlant(), Plant)


def test_random_starts_see_the_whole_target():
    plant = NominalPlant()
    rng = np.random.default_rng(0)
    for _ in range(50):
        plant.reset(rng)
        assert plant.read_features().visible


def test_start_pose_that_cannot_see_the_target_is_refused():
    with pytest.raises(ValueError, match="does not see all four corners"):
        NominalPlant().reset(np.random.default_rng(0), pose=(1.0, 0.0, math.pi))
    with pytest.raises(ValueError, match="no start pose"):
        NominalPlant(start=StartRegion(heading_deg=(80.0, 90.0))).reset(np.random.default_rng(0))


def test_unicycle_integration_is_exact_for_an_arc():
    plant = NominalPlant(dt=0.5)
    plant.reset(np.random.default_rng(0), pose=(1.0, 0.0, 0.0))
    plant.send_velocity(0.2, 0.4)
    plant.step_clock()
    radius = 0.2 / 0.4
    x, y, theta = plant.pose
    assert theta == pytest.approx(0.2)
    assert (x, y) == pytest.approx((1.0 + radius * math.sin(0.2), radius * (1 - math.cos(0.2))))


def test_latency_delivers_features_that_many_frames_late():
    quiet = Perturbations(pixel_noise_px=0.0, latency_frames=2, slip=0.0, focal_error=0.0, principal_offset_px=0.0)
    real, sim = PerturbedPlant(perturbations=quiet), NominalPlant(v_max=quiet.v_max, omega_max=quiet.omega_max)
    real.reset(np.random.default_rng(1))
    sim.reset(np.random.default_rng(2), pose=real.pose)
    seen_real, seen_sim = [], []
    for _ in range(6):
        seen_real.append(real.read_features().pixels)
        seen_sim.append(sim.read_features().pixels)
        for plant in (real, sim):
            plant.send_velocity(0.2, 0.1)
            plant.step_clock()
    for k in range(2, 6):
        np.testing.assert_allclose(seen_real[k], seen_sim[k - 2])


def test_dead_band_and_slip():
    p = Perturbations(slip=0.2, v_deadband=0.01, omega_deadband=0.02)
    plant = PerturbedPlant(perturbations=p)
    plant.reset(np.random.default_rng(0))
    plant.send_velocity(0.005, 0.01)
    assert plant._executed() == (0.0, 0.0)
    plant.send_velocity(0.2, 0.5)
    v, omega = plant._executed()
    assert 0.8 * 0.2 <= v <= 0.2 and 0.8 * 0.5 <= omega <= 0.5


def test_pixel_noise_has_the_requested_size():
    plant = PerturbedPlant(perturbations=Perturbations(pixel_noise_px=2.0, latency_frames=0))
    plant.reset(np.random.default_rng(0))
    true = plant._observe_now().pixels
    samples = []
    for _ in range(200):
        plant.send_velocity(0.0, 0.0)
        plant.step_clock()
        samples.append(plant.read_features().pixels - true)
    assert np.std(samples) == pytest.approx(2.0, rel=0.1)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"focal_error": 0.5}, r"focal_error must lie in \[0.0, 0.3\]"),
        ({"pixel_noise_px": -1.0}, "pixel_noise_px must lie in"),
        ({"latency_frames": 11}, r"latency_frames must be an int in \[0, 10\]"),
        ({"slip": 0.9}, "slip must lie in"),
        ({"v_deadband": 1.0}, "v_deadband must lie in"),
        ({"v_max": 0.0}, "v_max must lie in"),
    ],
)
def test_perturbation_sizes_out_of_range(kwargs, message):
    with pytest.raises(ValueError, match=message):
        Perturbations(**kwargs)
