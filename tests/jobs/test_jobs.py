import math
from dataclasses import dataclass

import numpy as np
import pytest

from aemadm_arena.experiments._common import Experiment
from aemadm_arena.jobs import cache as jobcache
from aemadm_arena.jobs import run_jobs
from aemadm_arena.tournament.entrants import Entrant
from aemadm_arena.training import Pretrained


def test_results_round_trip_exactly_without_pickle(tmp_path):
    value = {
        "sessions": np.array([0.25, 0.5]),
        "ratio": 0.1 + 0.2,
        "none": None,
        "flags": (True, False),
        "odd": [math.inf, np.float64(2.5), 3],
        "robot": Entrant("r", "epsilon-greedy", (("subtask_tables", {"attack": np.eye(2)}),), "r.npz", False, b"\x00z"),
        "tables": Pretrained({"attack": np.ones((2, 2))}, {"attack": 40}, {"attack": False}, {"attack": 0.25}),
    }
    jobcache.save(tmp_path / "x.npz", value)
    back = jobcache.load(tmp_path / "x.npz")
    assert back["ratio"] == 0.1 + 0.2 and back["none"] is None and back["flags"] == (True, False)
    assert back["odd"] == [math.inf, 2.5, 3]
    np.testing.assert_array_equal(back["sessions"], value["sessions"])
    robot = back["robot"]
    assert robot.checkpoint_bytes == b"\x00z" and robot.learn is False and robot.label == "r"
    np.testing.assert_array_equal(dict(robot.params)["subtask_tables"]["attack"], np.eye(2))
    assert back["tables"].episodes == {"attack": 40} and back["tables"].change == {"attack": 0.25}
    with np.load(tmp_path / "x.npz", allow_pickle=False) as data:  # loads without pickle
        assert "__tree__" in data


def test_anything_else_is_refused_by_name():
    with pytest.raises(TypeError, match="cannot hold a object"):
        jobcache.encode({"x": object()}, [])


def _square(job):
    return {"value": job[0] ** 2}


def test_run_jobs_reads_finished_jobs_back_instead_of_running_them(tmp_path):
    jobs = [(k,) for k in range(4)]
    with jobcache.job_cache(tmp_path / "cache"):
        first = run_jobs(_square, jobs, workers=1, desc="demo")
    assert len(list((tmp_path / "cache").glob("demo-*.npz"))) == 4

    def must_not_run(job):
        raise AssertionError(f"{job} ran again")

    with jobcache.job_cache(tmp_path / "cache"):
        again = run_jobs(must_not_run, jobs, workers=1, desc="demo")
    assert again == first


@dataclass(frozen=True)
class Config:
    seeds: int = 4
    workers: int = 1
    quick: bool = False

    @classmethod
    def smoke(cls):
        return cls(quick=True)


class Result:
    def __init__(self, values):
        self.values = values

    def to_json(self):
        return {"values": self.values}


def test_a_stopped_reproduction_resumes_and_its_cache_goes_when_it_is_done(tmp_path):
    ran = []

    def experiment(config, fail_at=None):
        def job(j):
            if j == (fail_at,):
                raise RuntimeError("stopped")
            ran.append(j)
            return j[0] * 10

        return Result([v for _, v in run_jobs(job, [(s,) for s in range(config.seeds)], workers=1, desc="x")])

    out = tmp_path / "out"
    report, plot = (lambda r, c: "report"), (lambda r, f: [])
    with pytest.raises(RuntimeError, match="stopped"):
        Experiment("demo", Config, lambda c: experiment(c, fail_at=2), report, plot).reproduce(out)
    assert ran == [(0,), (1,)] and len(list(tmp_path.glob(".out.demo.jobs-*"))) == 1
    ran.clear()
    Experiment("demo", Config, experiment, report, plot).reproduce(out)
    assert ran == [(2,), (3,)]  # only what the stopped run had not finished
    assert (out / "demo.json").read_text().count("30") == 1 and not list(tmp_path.glob(".out.demo.jobs-*"))
    Experiment("demo", Config, experiment, report, plot).reproduce(out, seeds=2)  # another config
    assert ran == [(2,), (3,), (0,), (1,)]


def test_a_damaged_cache_file_is_run_again(tmp_path):
    jobs = [(k,) for k in range(2)]
    with jobcache.job_cache(tmp_path / "cache"):
        run_jobs(_square, jobs, workers=1, desc="demo")
    victim = sorted((tmp_path / "cache").glob("demo-*.npz"))[0]
    victim.write_bytes(b"not a zip")
    with jobcache.job_cache(tmp_path / "cache"):
        assert run_jobs(_square, jobs, workers=1, desc="demo") == [((0,), {"value": 0}), ((1,), {"value": 1})]


def _seeded_draws(job):
    return {"seed": job[0], "draws": np.random.default_rng(job[0]).random(3)}


def _fails_on_two(job):
    if job[0] == 2:
        raise ValueError("job 2 failed")
    return job[0]


def test_the_ray_backend_gives_the_local_results_keeps_them_and_raises_a_job_s_own_error(tmp_path):
    pytest.importorskip("ray")
    from aemadm_arena.jobs import backend

    jobs = [(k,) for k in (5, 3, 8, 1)]
    local = run_jobs(_seeded_draws, jobs, workers=2, desc="draws")
    with backend("ray", workers=2):
        with jobcache.job_cache(tmp_path / "cache"):
            on_ray = run_jobs(_seeded_draws, jobs, desc="draws")
        with pytest.raises(ValueError, match=r"^job 2 failed$"):  # the job's error, not Ray's wrapper
            run_jobs(_fails_on_two, [(1,), (2,)], desc="fails")
    assert [job for job, _ in on_ray] == [(1,), (3,), (5,), (8,)] == [job for job, _ in local]
    for (_, a), (_, b) in zip(local, on_ray, strict=True):
        np.testing.assert_array_equal(a["draws"], b["draws"])
    assert len(list((tmp_path / "cache").glob("draws-*.npz"))) == 4  # kept for resuming, as on local processes


def test_a_backend_is_named_from_the_list():
    from aemadm_arena.jobs import backend

    with pytest.raises(ValueError, match=r"backend must be one of local, ray; got 'dask'"), backend("dask"):
        pass
    with pytest.raises(ValueError, match="address is for the ray backend"), backend("local", address="h:6379"):
        pass
