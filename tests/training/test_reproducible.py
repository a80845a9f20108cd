"""What a deep training reproduces: the same policy from the same seed on this host, and on another host
whose torch, numpy and CPU capability are the recorded ones, the recorded checksum of a short run."""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

import numpy as np
import pytest

torch = pytest.importorskip("torch")

from aemadm_arena.training.marl import MarlTrainConfig, PoolConfig, train_marl  # noqa: E402

RECORDED = Path(__file__).with_name("recorded_training.json")
SHORT = MarlTrainConfig(
    "ippo", team_sizes=(1, 1), num_envs=12, steps=256, eval_rounds=0, max_cycles=60,
    pool=PoolConfig(bots=("tracker",), learners=("reference:epsilon-greedy",), snapshot_every=128),
    params=(("n_steps", 32), ("batch_size", 64)),
)  # fmt: skip


def host() -> dict[str, str]:
    return {"torch": torch.__version__, "numpy": np.__version__, "cpu": torch.backends.cpu.get_cpu_capability()}


def checksum() -> str:
    digest = hashlib.sha256()
    for name, array in sorted(train_marl(SHORT).agent._arrays().items()):
        digest.update(name.encode())
        digest.update(np.ascontiguousarray(array).tobytes())
    return digest.hexdigest()


def test_a_short_training_gives_one_policy_and_the_recorded_one_where_the_host_matches():
    first = checksum()
    assert checksum() == first  # one torch thread, deterministic algorithms: the same seed, the same bytes
    assert not torch.are_deterministic_algorithms_enabled()  # the training's settings were put back
    recorded = json.loads(RECORDED.read_text())
    if recorded["host"] != host():
        pytest.skip(f"recorded on {recorded['host']}, this host is {host()}: only the same-host part runs")
    assert first == recorded["checksum"], "the short training gives other weights than recorded on this host"


if __name__ == "__main__":  # re-record after a deliberate change: python tests/training/test_reproducible.py
    RECORDED.write_text(json.dumps({"host": host(), "checksum": checksum()}, indent=2) + "\n")
