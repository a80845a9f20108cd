import json
import zipfile
from pathlib import Path

import numpy as np
import pytest

from aemadm_arena.checkpoint import CheckpointError, load_checkpoint, save_checkpoint

MARKER = Path("/tmp/aemadm-arena-pickle-ran")


class Exploit:
    """Unpickling this would write MARKER: a loader that executes file content fails the test."""

    def __reduce__(self):
        return (MARKER.write_text, ("executed",))


def test_round_trip(tmp_path):
    path = tmp_path / "ck.npz"
    arrays = {"q": np.arange(6.0).reshape(2, 3), "counts": np.array([1, 2], dtype=np.int64)}
    save_checkpoint(path, arrays, {"kind": "test", "seed": 3})
    loaded, meta = load_checkpoint(path, kind="test")
    np.testing.assert_array_equal(loaded["q"], arrays["q"])
    assert loaded["counts"].dtype == np.int64 and meta["seed"] == 3 and meta["schema_version"] == 1
    assert meta["shapes"]["q"] == {"shape": [2, 3], "dtype": "<f8"}
    assert [p.name for p in tmp_path.iterdir()] == ["ck.npz"]  # no temp file left behind


def test_a_checkpoint_written_to_memory_is_the_bytes_a_file_gets_and_loads_from_them(tmp_path):
    import io

    arrays, meta = {"q": np.arange(4.0)}, {"kind": "test"}
    buffer = io.BytesIO()
    save_checkpoint(buffer, arrays, meta)
    save_checkpoint(tmp_path / "ck.npz", arrays, meta)
    from_bytes, _ = load_checkpoint(buffer.getvalue(), kind="test")
    from_file, _ = load_checkpoint(tmp_path / "ck.npz", kind="test")
    np.testing.assert_array_equal(from_bytes["q"], from_file["q"])
    assert not list(tmp_path.glob(".*"))  # nothing temporary left beside the file


def test_overwrite_is_atomic_and_keeps_the_old_file_on_failure(tmp_path):
    path = tmp_path / "ck.npz"
    save_checkpoint(path, {"q": np.zeros(2)}, {"kind": "test"})
    with pytest.raises(TypeError, match="dtype object"):
        save_checkpoint(path, {"q": np.array([object()], dtype=object)}, {"kind": "test"})
    assert load_checkpoint(path)[0]["q"].shape == (2,)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["ck.npz"]


def test_truncated_file(tmp_path):
    path = tmp_path / "ck.npz"
    save_checkpoint(path, {"q": np.random.default_rng(0).normal(size=(50, 4))}, {"kind": "test"})
    path.write_bytes(path.read_bytes()[:-40])
    with pytest.raises(CheckpointError, match=r"ck\.npz.*(truncated|corrupted)"):
        load_checkpoint(path)


def test_corrupted_bytes(tmp_path):
    path = tmp_path / "ck.npz"
    save_checkpoint(path, {"q": np.random.default_rng(0).normal(size=(50, 4))}, {"kind": "test"})
    data = bytearray(path.read_bytes())
    middle = len(data) // 3
    data[middle : middle + 8] = b"\xff" * 8
    path.write_bytes(bytes(data))
    with pytest.raises(CheckpointError, match=r"ck\.npz"):
        load_checkpoint(path)


def test_pickle_bearing_file_is_refused_and_never_executed(tmp_path):
    MARKER.unlink(missing_ok=True)
    path = tmp_path / "evil.npz"
    with zipfile.ZipFile(path, "w") as zf:
        with zf.open("q.npy", "w") as fh:
            np.save(fh, np.array([Exploit()], dtype=object), allow_pickle=True)
        meta = {"schema_version": 1, "kind": "test", "shapes": {"q": {"shape": [1], "dtype": "|O"}}}
        with zf.open("__metadata__.npy", "w") as fh:
            np.save(fh, np.frombuffer(json.dumps(meta).encode(), dtype=np.uint8))
    with pytest.raises(CheckpointError, match="pickled objects"):
        load_checkpoint(path)
    assert not MARKER.exists()


def _write_raw(path, arrays, meta):
    np.savez(path, **arrays, __metadata__=np.frombuffer(json.dumps(meta).encode(), dtype=np.uint8))


@pytest.mark.parametrize(
    ("meta", "message"),
    [
        ({"schema_version": 1, "kind": "test", "shapes": {"q": {"shape": [3], "dtype": "<f8"}}}, "metadata says"),
        ({"schema_version": 1, "kind": "test", "shapes": {"other": {"shape": [2], "dtype": "<f8"}}}, "do not match"),
        ({"schema_version": 99, "kind": "test", "shapes": {}}, "schema_version 99"),
        ({"schema_version": 1, "kind": "test"}, "shapes"),
    ],
)
def test_mismatched_metadata(tmp_path, meta, message):
    path = tmp_path / "ck.npz"
    _write_raw(path, {"q": np.zeros(2)}, meta)
    with pytest.raises(CheckpointError, match=message):
        load_checkpoint(path)


def test_missing_metadata_wrong_kind_and_bad_path(tmp_path):
    plain = tmp_path / "plain.npz"
    np.savez(plain, q=np.zeros(2))
    with pytest.raises(CheckpointError, match="not an aemadm-arena checkpoint"):
        load_checkpoint(plain)
    path = tmp_path / "ck.npz"
    save_checkpoint(path, {"q": np.zeros(2)}, {"kind": "qtable"})
    with pytest.raises(CheckpointError, match="expected 'agent'"):
        load_checkpoint(path, kind="agent")
    with pytest.raises(FileNotFoundError, match="does not exist"):
        load_checkpoint(tmp_path / "missing.npz")
    with pytest.raises(ValueError, match=r"must end in \.npz"):
        save_checkpoint(tmp_path / "ck.pkl", {"q": np.zeros(1)}, {})
    with pytest.raises(ValueError, match="not allowed"):
        save_checkpoint(path, {"__metadata__": np.zeros(1)}, {})


def test_junk_is_not_called_pickled(tmp_path):
    path = tmp_path / "junk.npz"
    path.write_bytes(b"just some text, not an archive")
    with pytest.raises(CheckpointError, match=r"junk\.npz: not an \.npz archive") as info:
        load_checkpoint(path)
    assert "holds pickled" not in str(info.value)


def test_a_declared_size_that_does_not_match_the_member_is_refused_before_reading(tmp_path):
    import json

    path = tmp_path / "ck.npz"
    save_checkpoint(path, {"q": np.zeros((4, 2))}, {"kind": "test"})
    with np.load(path) as npz:
        meta = json.loads(npz["__metadata__"].tobytes())
        q = npz["q"]
    meta["shapes"]["q"]["shape"] = [100_000, 8]  # 6.4 MB declared in a file of a few hundred bytes
    tampered = tmp_path / "tampered.npz"
    np.savez(tampered, q=q, __metadata__=np.frombuffer(json.dumps(meta).encode(), dtype=np.uint8))
    with pytest.raises(CheckpointError, match=r"tampered\.npz: array 'q' declares <f8 \[100000, 8\]"):
        load_checkpoint(tampered)


def test_byte_flipped_checkpoints_only_ever_raise_checkpoint_error(tmp_path):
    path = tmp_path / "ck.npz"
    save_checkpoint(path, {"q": np.random.default_rng(0).normal(size=(20, 4)), "n": np.arange(8)}, {"kind": "t"})
    original = path.read_bytes()
    rng = np.random.default_rng(1)
    for trial in range(300):
        data = bytearray(original)
        for i in rng.integers(0, len(data), size=int(rng.integers(1, 4))):
            data[i] ^= int(rng.integers(1, 256))
        flipped = tmp_path / f"f{trial}.npz"
        flipped.write_bytes(bytes(data))
        try:
            load_checkpoint(flipped)
        except CheckpointError as exc:
            assert f"f{trial}.npz" in str(exc)
        flipped.unlink()


def test_a_save_cleans_up_what_a_killed_save_left_and_a_failed_one_leaves_nothing(tmp_path):
    path = tmp_path / "ck.npz"
    (tmp_path / ".ck.npz.abc123.tmp").write_bytes(b"half a file")  # a save killed midway
    save_checkpoint(path, {"q": np.zeros((2, 2))}, {"kind": "test"})
    assert sorted(p.name for p in tmp_path.iterdir()) == ["ck.npz"]
    with pytest.raises(TypeError):
        save_checkpoint(path, {"q": np.zeros((2, 2))}, {"kind": object()})  # metadata that is not JSON
    assert sorted(p.name for p in tmp_path.iterdir()) == ["ck.npz"]
