"""The recipes under examples/ run a few thousand steps each (or skip, saying which library is missing)."""

import importlib.util
import os
import sys
from pathlib import Path

import numpy as np
import pytest

EXAMPLES = Path(__file__).parent.parent / "examples"


def load(name):
    spec = importlib.util.spec_from_file_location(name, EXAMPLES / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module


def test_supersuit_parameter_shared_ppo_with_kept_dead_agents():
    pytest.importorskip("supersuit", reason="the [interop] extra is not installed")
    model = load("supersuit_ppo_shared").main(["--steps", "4000", "--eval-rounds", "1"])
    assert model.num_timesteps >= 4000 and all(0.0 <= r <= 1.0 for r in model.score_ratios)


def test_maskable_ppo_on_tank_duel_reads_the_envs_masks():
    pytest.importorskip("sb3_contrib", reason="the [interop] extra is not installed")
    model = load("maskable_ppo_duel").main(["--steps", "2048", "--eval-rounds", "1"])
    assert model.num_timesteps >= 2048 and all(0.0 <= r <= 1.0 for r in model.score_ratios)


def test_tianshou_trains_dqn_for_blue_and_reports_before_and_after(capsys):
    pytest.importorskip("tianshou", reason="the [interop] extra is not installed")
    result = load("tianshou_arena").main(["--steps", "1500", "--eval-rounds", "1"])
    assert result["buffer"] >= 1500 and 0.0 <= result["before"] <= 1.0 and 0.0 <= result["after"] <= 1.0
    out = capsys.readouterr().out
    assert "before" in out and "Sequence has shape" not in out


def test_torchrl_reinforce_through_its_pettingzoo_wrapper_reports_before_and_after(capsys):
    pytest.importorskip("torchrl", reason="the [interop] extra is not installed")
    result = load("torchrl_arena").main(["--iterations", "2", "--steps", "150", "--max-cycles", "150",
                                         "--eval-rounds", "1"])  # fmt: skip
    assert result["steps"] == 300 and 0.0 <= result["ratio_before"] <= 1.0 and 0.0 <= result["ratio_after"] <= 1.0
    assert "before" in capsys.readouterr().out


def test_rllib_ppo_on_the_parallel_env():
    """Skipped in the main environment; run in RLlib's own by ``make rllib`` (which ``.ci/run`` calls, with
    ``AEMADM_REQUIRE_RLLIB=1``: there a missing RLlib fails the test instead of skipping it)."""
    try:
        import ray.rllib  # noqa: F401
    except ImportError as exc:
        if os.environ.get("AEMADM_REQUIRE_RLLIB") == "1":
            raise RuntimeError(f"AEMADM_REQUIRE_RLLIB=1 but ray[rllib] cannot be imported: {exc}") from exc
        pytest.skip(
            f"ray[rllib] is not installed here ({exc}): ray[rllib] 2.61.0 requires gymnasium==1.2.2, so it has an "
            "environment of its own: make rllib"
        )
    result = load("rllib_ppo_arena").main(["--iterations", "1"])
    assert len(result["returns"]) == 1 and result["env_runners"]["num_env_steps_sampled"] > 0


def test_rllib_ppo_on_batched_tank_duel_arenas():
    """RLlib's env runner builds its envs with gymnasium.make_vec: the batched arena (``make rllib``)."""
    try:
        import ray.rllib  # noqa: F401
    except ImportError as exc:
        if os.environ.get("AEMADM_REQUIRE_RLLIB") == "1":
            raise RuntimeError(f"AEMADM_REQUIRE_RLLIB=1 but ray[rllib] cannot be imported: {exc}") from exc
        pytest.skip(f"ray[rllib] is not installed here ({exc}): make rllib")
    result = load("rllib_ppo_duel_batched").main(["--iterations", "1", "--num-envs", "16", "--max-cycles", "30"])
    assert result["env_runners"]["num_env_steps_sampled"] >= 1024
    assert np.isfinite(result["returns"][0])  # rounds of 30 steps ended in the batch
