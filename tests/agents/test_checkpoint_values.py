"""Checkpoint values checked whatever the dtype a tampered file declares, and sizes capped."""

import numpy as np
import pytest
from gymnasium import spaces

import aemadm_arena.agents as agents
import aemadm_arena.checkpoint as qtable
from aemadm_arena.checkpoint import CheckpointError, load_checkpoint, save_checkpoint


def saved(tmp_path, name="ae", **params):
    path = tmp_path / f"{name}.npz"
    agents.make(name, spaces.Discrete(5), spaces.Discrete(3), seed=0, **params).save(path)
    return path


def tampered(path, out, arrays=None, **meta_changes):
    """A consistent file (its metadata declares what it holds) with other values."""
    data, meta = load_checkpoint(path)
    data.update(arrays or {})
    meta.update(meta_changes)
    for key in ("shapes", "schema_version"):
        meta.pop(key)
    save_checkpoint(out, data, meta)
    return out


@pytest.mark.parametrize(
    ("arrays", "message"),
    [
        ({"q": np.full((5, 3), "nan")}, "'q' must have dtype float64; got <U3"),
        ({"q": np.full((5, 3), complex("nan"))}, "'q' must have dtype float64; got complex128"),
        ({"strategy__counts": np.full((5, 3), 2**64 - 1, dtype=np.uint64)}, "'counts' must have dtype int64"),
        ({"q": np.zeros((5, 3), dtype=np.float32)}, "'q' must have dtype float64; got float32"),
        ({"strategy__counts": np.full((5, 3), "2")}, "'counts' must have dtype int64; got <U1"),
        ({"strategy__epsilons": np.full(5, "one")}, "'epsilons' must have dtype float64; got <U3"),
    ],
)
def test_values_of_another_dtype_are_refused_not_cast(tmp_path, arrays, message):
    bad = tampered(saved(tmp_path), tmp_path / "bad.npz", arrays)
    with pytest.raises(CheckpointError, match=message):
        agents.load(bad)


@pytest.mark.parametrize("temperature", [-1.0, 0.0, 1e-320, 5.0])
def test_a_softmax_sa_temperature_its_annealing_never_reaches_is_refused(tmp_path, temperature):
    bad = tampered(
        saved(tmp_path, "softmax-sa"), tmp_path / "bad.npz", {"strategy__temperature": np.array(temperature)}
    )
    with pytest.raises(CheckpointError, match=r"'temperature' must be in \[0.01, 0.1\]"):
        agents.load(bad)


def test_the_paper_variant_keeps_its_negative_temperatures(tmp_path):
    path = saved(tmp_path, "softmax-sa", variant="paper")
    agent = agents.load(tampered(path, tmp_path / "neg.npz", {"strategy__temperature": np.array(-0.05)}))
    assert float(agent.strategy.temperature) == -0.05


@pytest.mark.parametrize(
    "rng_state",
    [
        {"bit_generator": "PCG64", "state": {"state": 0, "inc": 1}, "has_uint32": 0, "uinteger": 0},
        {"bit_generator": "PCG64", "state": {"state": 5, "inc": 0}, "has_uint32": 0, "uinteger": 0},
        {"bit_generator": "PCG64", "state": {"state": -1, "inc": 3}, "has_uint32": 0, "uinteger": 0},
        {"bit_generator": "MT19937", "state": {"key": [0], "pos": 0}},
        "0",
    ],
)
def test_generator_states_no_seed_gives_are_refused(tmp_path, rng_state):
    bad = tampered(saved(tmp_path), tmp_path / "bad.npz", rng_state=rng_state)
    with pytest.raises(CheckpointError, match="rng_state"):
        agents.load(bad)


def test_declared_sizes_are_capped_before_anything_is_decompressed(tmp_path, monkeypatch):
    path = saved(tmp_path)
    monkeypatch.setattr(qtable, "MAX_ARRAY_BYTES", 64)
    with pytest.raises(CheckpointError, match="its arrays declare more than"):
        agents.load(path)


@pytest.mark.parametrize("space", [[1, 2], "Discrete(5)", 7])
def test_a_space_of_the_wrong_json_type_is_one_checkpoint_error(tmp_path, space):
    bad = tampered(saved(tmp_path), tmp_path / "bad.npz", observation_space=space)
    with pytest.raises(CheckpointError, match="a space is described by a JSON object"):
        agents.load(bad)


def test_a_tournament_entrant_names_the_users_file_never_a_temporary_one(tmp_path):
    from aemadm_arena.tournament import parse_entrants

    path = tmp_path / "mine.npz"
    agents.make("ae", spaces.Discrete(320), spaces.Discrete(4), seed=0).save(path)
    bad = tampered(path, tmp_path / "theirs.npz", {"q": np.full((320, 4), "nan")})
    (entrant,) = parse_entrants(str(bad))
    with pytest.raises(CheckpointError) as exc:
        entrant.build(spaces.Discrete(320), spaces.Discrete(4), seed=0)
    assert str(exc.value).startswith(str(bad)) and "/tmp" not in str(exc.value).replace(str(tmp_path), "")


def test_bytes_load_like_the_file(tmp_path):
    path = saved(tmp_path)
    from_bytes = agents.load(path.read_bytes(), name="given.npz")
    assert np.array_equal(from_bytes.q, agents.load(path).q)
    with pytest.raises(CheckpointError, match=r"^given\.npz: not an \.npz archive"):
        agents.load(b"not a zip", name="given.npz")


def test_spaces_whose_table_a_checkpoint_cannot_hold_are_refused_before_allocating(tmp_path):
    path = saved(tmp_path)
    _, meta = load_checkpoint(path)
    space = {**meta["observation_space"], "n": 10**9}
    bad = tampered(path, tmp_path / "big.npz", observation_space=space)
    with pytest.raises(CheckpointError, match=r"Discrete\(1000000000\) x Discrete\(3\) need a table of 22888 MiB"):
        agents.load(bad)


@pytest.mark.parametrize("special", ["/dev/zero", "fifo", "folder"])
def test_a_device_fifo_or_folder_is_not_a_checkpoint_and_is_never_opened(tmp_path, special):
    import os

    path = {"/dev/zero": "/dev/zero", "fifo": str(tmp_path / "ck.npz"), "folder": str(tmp_path)}[special]
    if special == "fifo":
        os.mkfifo(path)  # opening it for reading would block until a writer comes
    with pytest.raises(CheckpointError, match="is not a regular file"):
        agents.load(path)
