"""The tools that judge the code are pinned exactly, the lock holds them at those pins, and the library keeps ranges."""

from pathlib import Path

import pytest
import tomllib
from packaging.requirements import Requirement
from packaging.utils import canonicalize_name

ROOT = Path(__file__).parent.parent
PINNED = ("lint.in", "test.in", "docs.in")
JUDGES = {"ruff", "mypy", "import-linter", "pytest", "pytest-xdist", "hypothesis"}


def requirements(path: Path) -> list[Requirement]:
    lines = (line.split("#", 1)[0].strip() for line in path.read_text().splitlines())
    return [Requirement(line) for line in lines if line]


def locked() -> dict[str, str]:
    pins = {}
    for requirement in requirements(ROOT / "requirements" / "dev.txt"):
        (spec,) = requirement.specifier
        assert spec.operator == "==", f"the lock pins {requirement} by {spec.operator}"
        pins[canonicalize_name(requirement.name)] = spec.version
    return pins


def pyproject() -> dict:
    return tomllib.loads((ROOT / "pyproject.toml").read_text())


@pytest.mark.parametrize("name", PINNED)
def test_the_judges_are_pinned_exactly_and_locked_at_their_pins(name):
    lock = locked()
    for requirement in requirements(ROOT / "requirements" / name):
        (spec,) = requirement.specifier
        assert spec.operator == "==", f"requirements/{name}: {requirement} must be pinned with =="
        key = canonicalize_name(requirement.name)
        assert lock.get(key) == spec.version, f"requirements/dev.txt has {key} {lock.get(key)}: run make lock"


def test_every_judge_is_pinned_and_none_is_a_range_in_pyproject():
    pinned = {canonicalize_name(r.name) for name in PINNED for r in requirements(ROOT / "requirements" / name)}
    assert pinned >= JUDGES
    project = pyproject()["project"]
    declared = [*project["dependencies"], *(d for extra in project["optional-dependencies"].values() for d in extra)]
    assert not {canonicalize_name(Requirement(d).name) for d in declared} & JUDGES


def test_the_lock_holds_every_dependency_of_the_test_environment():
    lock = locked()
    project = pyproject()["project"]
    for declared in [*project["dependencies"], *project["optional-dependencies"]["dev"]]:
        requirement = Requirement(declared)
        version = lock.get(canonicalize_name(requirement.name))
        assert version is not None, f"{requirement.name} is not in requirements/dev.txt: run make lock"
        assert requirement.specifier.contains(version, prereleases=True), f"{requirement} vs the lock's {version}"


def test_the_runtime_dependencies_stay_ranges():
    for declared in pyproject()["project"]["dependencies"]:
        assert all(spec.operator != "==" for spec in Requirement(declared).specifier), declared
