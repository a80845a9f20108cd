"""Ray for the package's two pools (the tournament's matches, :func:`aemadm_arena.jobs.run_jobs`' jobs): a
session that starts a local Ray or joins a cluster, and a task's results as they finish.

A session this process starts is its own: shut down at the end, and reaped by a small watchdog process if
this one dies without shutting it down (Ray's own processes would outlive it for minutes). Every host gets
this package's code (the installed or the working copy) and runs one thread a task.
"""

from __future__ import annotations

import contextlib
import os
import subprocess
import sys
from collections.abc import Generator, Iterator, Sequence
from pathlib import Path
from typing import Any

from aemadm_arena.errors import MissingExtraError

__all__ = ["BACKENDS", "finished", "session"]

#: where the package's pools run: local processes, or Ray
BACKENDS = ("local", "ray")

_PACKAGE = Path(__file__).resolve().parent  # aemadm_arena itself, as every host must import it


def _import_ray() -> Any:
    try:
        import ray
    except ImportError:
        raise MissingExtraError("--backend ray needs Ray: pip install 'aemadm-arena[ray]'") from None
    return ray


@contextlib.contextmanager
def session(workers: int, address: str | None = None) -> Iterator[Any]:
    """The ``ray`` module with a session: the one already running, else a cluster's (``address`` or
    ``RAY_ADDRESS``), else a local one of ``workers`` CPUs."""
    ray = _import_ray()
    if ray.is_initialized():
        yield ray
        return
    address = address or os.environ.get("RAY_ADDRESS")
    ray.init(
        address=address,
        include_dashboard=False,
        log_to_driver=False,
        runtime_env={"py_modules": [str(_PACKAGE)], "env_vars": {"OMP_NUM_THREADS": "1"}},
        num_cpus=None if address else workers,
    )
    watchdog = None if address else _reaper(ray)
    try:
        yield ray
    finally:
        ray.shutdown()
        if watchdog is not None:
            watchdog.kill()
            watchdog.wait()


def finished(ray: Any, refs: Sequence[Any]) -> Generator[tuple[int, Any], None, None]:
    """``(index, result)`` of each task of ``refs`` as it finishes; a task's own exception is raised as it is
    (not Ray's wrapper), and the tasks still running when the caller stops are cancelled."""
    index = {ref: i for i, ref in enumerate(refs)}
    waiting = list(refs)
    try:
        while waiting:
            done, waiting = ray.wait(waiting, num_returns=1)
            try:
                result = ray.get(done[0])
            except ray.exceptions.RayTaskError as exc:
                cause = getattr(exc, "cause", None)
                if isinstance(cause, Exception):
                    raise cause from None
                raise
            yield index[done[0]], result
    finally:
        for ref in waiting:
            ray.cancel(ref, force=True)


_REAPER = """
import os, signal, sys, time
parent, pids = int(sys.argv[1]), [int(p) for p in sys.argv[2:]]
while True:
    try:
        os.kill(parent, 0)
    except ProcessLookupError:
        break
    if os.getppid() != parent:
        break
    time.sleep(0.2)
def children(pid):
    found = []
    for entry in os.listdir("/proc") if os.path.isdir("/proc") else []:
        try:
            with open(f"/proc/{entry}/stat") as f:
                if int(f.read().rsplit(")", 1)[1].split()[1]) == pid:
                    found.append(int(entry))
        except (OSError, ValueError, IndexError):
            pass
    return found
doomed = [c for p in pids for c in children(p)] + pids
for pid in doomed:
    try:
        os.kill(pid, signal.SIGKILL)
    except OSError:
        pass
"""


def _reaper(ray: Any) -> subprocess.Popen[bytes] | None:
    """A small process that kills the local Ray this run started (and its workers) when the run's process
    dies without shutting it down (SIGKILL, SIGTERM)."""
    node = getattr(getattr(ray, "_private", None), "worker", None)
    node = getattr(node, "_global_node", None)
    processes = getattr(node, "all_processes", None) or {}
    pids = [str(p.process.pid) for infos in processes.values() for p in infos if getattr(p, "process", None)]
    if not pids:
        return None
    return subprocess.Popen(
        [sys.executable, "-c", _REAPER, str(os.getpid()), *pids],
        stdin=subprocess.DEVNULL,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,  # not in the run's process group: a Ctrl-C or kill of the group spares it
    )
