import os
import signal
import subprocess
import sys
import time


def test_a_sigterm_while_writing_removes_the_staging_folder(tmp_path):
    script = f"""
import time
from dataclasses import dataclass
from aemadm_arena.experiments._common import Experiment

@dataclass(frozen=True)
class Config:
    seeds: int = 1
    workers: int = 1
    @classmethod
    def smoke(cls):
        return cls()

class Result:
    def to_json(self):
        return {{}}

def slow_plot(result, folder):
    time.sleep(60)
    return []

Experiment("demo", Config, lambda c: Result(), lambda r, c: "report", slow_plot).reproduce({str(tmp_path / "out")!r},
                                                                                      quick=True)
"""
    proc = subprocess.Popen([sys.executable, "-c", script])
    deadline = time.time() + 60
    while time.time() < deadline and not list(tmp_path.glob(".out.staging-*/demo.md")):
        time.sleep(0.05)
    assert list(tmp_path.glob(".out.staging-*")), "the run never reached its writing phase"
    os.kill(proc.pid, signal.SIGTERM)
    assert proc.wait(timeout=30) == 128 + signal.SIGTERM
    assert not list(tmp_path.glob(".out.staging-*")) and not (tmp_path / "out").exists()
