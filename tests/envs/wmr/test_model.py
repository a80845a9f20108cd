import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from aemadm_arena.envs.wmr.model import Camera, Geometry, depth_from_size, ibvs_command, interaction_matrix, project

G, CAM = Geometry(), Camera()


@settings(max_examples=60)
@given(
    st.floats(0.5, 1.3),
    st.floats(-0.2, 0.2),
    st.floats(-0.3, 0.3),
    st.floats(-0.5, 0.5),
    st.floats(-1.0, 1.0),
)
def test_reduced_interaction_matrix_matches_finite_differences(x, y, theta, v, omega):
    pose = (x, y, theta)
    s, depth = project(pose, G)
    dt = 1e-6
    moved = (x + v * math.cos(theta) * dt, y + v * math.sin(theta) * dt, theta + omega * dt)
    s_next, _ = project(moved, G)
    numeric = ((s_next - s) / dt).ravel()
    np.testing.assert_allclose(
        interaction_matrix(s, depth, G.camera_offset) @ [v, omega], numeric, rtol=1e-4, atol=1e-5
    )


def test_goal_pose_sees_a_centred_square():
    s, depth = project(G.goal_pose(), G)
    pixels = CAM.to_pixels(s)
    np.testing.assert_allclose(depth, 0.5)
    side = CAM.fx * G.target_size / G.goal_distance  # 240 px
    np.testing.assert_allclose(
        pixels,
        [
            [320 - side / 2, 240 - side / 2],
            [320 + side / 2, 240 - side / 2],
            [320 + side / 2, 240 + side / 2],
            [320 - side / 2, 240 + side / 2],
        ],
    )


def test_depth_from_apparent_size():
    s, depth = project((1.0, 0.0, 0.0), G)
    assert depth_from_size(CAM.to_pixels(s), CAM, G.target_size) == pytest.approx(depth.mean())
    with pytest.raises(ValueError, match="corners coincide"):
        depth_from_size(np.zeros((4, 2)), CAM, G.target_size)


def test_target_behind_the_camera_has_negative_depth():
    _, depth = project((1.0, 0.0, math.pi), G)
    assert np.all(depth < 0)


@pytest.mark.parametrize(
    "matrix",
    [
        np.zeros((8, 2)),
        np.ones((8, 2)),
        np.full((8, 2), np.nan),
        np.array([[1e300, 0.0]] * 8),
        np.array([[1e-300, 0.0]] * 8),
    ],
    ids=["zero", "rank-1", "nan", "huge", "tiny"],
)
def test_ibvs_command_is_finite_for_singular_or_broken_matrices(matrix):
    v, omega = ibvs_command(np.ones(8) * 0.1, matrix, matrix, 0.5, 1.5)
    assert math.isfinite(v) and math.isfinite(omega)


def test_ibvs_command_hand_example():
    l_matrix = np.tile(np.eye(2), (4, 1))  # pinv = I / 4 stacked
    v, omega = ibvs_command(np.tile([0.2, -0.4], 4), l_matrix, l_matrix, 1.0, 1.5)
    assert (v, omega) == pytest.approx((-0.3, 0.6))


def test_camera_validation():
    with pytest.raises(ValueError, match="fx and fy must be > 0"):
        Camera(fx=0.0)
    with pytest.raises(ValueError, match="width and height"):
        Camera(width=1)
