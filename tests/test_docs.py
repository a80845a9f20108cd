import importlib.util
import json
import re
from pathlib import Path

import pytest

DOCS = Path(__file__).parent.parent / "docs"


def load(path):
    """A script of the docs (docs/make_*.py, studies/*.py) as a module."""
    spec = importlib.util.spec_from_file_location(path.stem, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def load_page_maker():
    return load(DOCS / "make_env_pages.py")


def test_env_pages_match_the_env_docstrings():
    maker = load_page_maker()
    for name, (module, title) in maker.PAGES.items():
        assert (DOCS / "envs" / name).read_text() == maker.page(module, title), (
            f"run python docs/make_env_pages.py ({name})"
        )


def test_every_registered_env_has_a_page():
    from aemadm_arena.envs import ENV_IDS, PETTINGZOO_IDS

    maker = load_page_maker()
    documented = " ".join(title for _, title in maker.PAGES.values())
    for env_id in [*ENV_IDS, *PETTINGZOO_IDS]:
        short = env_id.split("/")[1].replace("tank_arena-v", "tank_arena_v")
        assert short in documented, env_id


def test_readme_starts_with_the_two_commands():
    lines = (DOCS.parent / "README.md").read_text().splitlines()
    block = lines[lines.index("```bash") + 1 : lines.index("```bash") + 3]
    assert block[0].startswith("make demo") and block[1].startswith("make test")
    assert "make test" in (DOCS.parent / ".ci" / "run").read_text()


def test_benchmark_tables_match_the_benchmark_json():
    maker = load(DOCS / "make_benchmark_tables.py")
    for page, sections in (
        (DOCS / "benchmarks.md", maker.SECTIONS),
        (DOCS.parent / "README.md", maker.README_SECTIONS),
    ):
        text = page.read_text()
        for name, make in sections.values():
            data = json.loads((DOCS / "benchmarks" / f"{name}.json").read_text())
            assert make(data) in text, f"run python docs/make_benchmark_tables.py ({page.name}: {name})"


def test_the_readme_is_a_short_front_door_whose_times_come_from_benchmarks():
    lines = (DOCS.parent / "README.md").read_text().splitlines()
    assert len(lines) <= 150
    generated = "\n".join(lines).split("<!-- readme-timings -->")[1].split("<!-- /readme-timings -->")[0]
    rest = "\n".join(lines).replace(generated, "")
    assert not re.search(r"\b\d+(\.\d+)? ?(s|min|minutes|seconds)\b", rest), "a time outside the generated block"


def test_the_results_page_links_every_report_and_copies_none():
    maker = load(DOCS / "make_results.py")
    index = (DOCS / "results" / "index.md").read_text()
    assert len(index.splitlines()) <= 120
    for name in maker.REPORTS:
        report = maker.report(name)
        assert report.exists() and f"]({name}/{name}.md)" in index, name
        assert "Smoke run" not in report.read_text(), f"docs/results/{name} holds a --quick run"
    searches = (DOCS / "results" / "searches.md").read_text()
    for algorithm in maker.SEARCHES:
        for stage in maker.STAGES:
            folder = maker.search_folder(algorithm, stage)
            if (folder / f"{stage}.md").exists():
                assert f"]({folder.relative_to(DOCS / 'results').as_posix()}/{stage}.md)" in searches
                assert "Smoke run" not in (folder / f"{stage}.md").read_text(), f"{stage} {algorithm}: a --quick run"


@pytest.mark.parametrize("suite", ["arena-v0", "arena-v1"])
def test_the_evaluation_page_holds_each_reference_table_as_generated(suite):
    maker = load(DOCS / "make_results.py")
    begin, end = maker.markers(suite)
    page = (DOCS / "evaluation.md").read_text()
    assert f"{begin}\n{maker.reference_section(suite)}\n{end}" in page, "run python docs/make_results.py"


def test_env_pages_carry_no_raw_rest_markup():
    for path in (DOCS / "envs").glob("*.md"):
        text = path.read_text().replace("```", "")
        assert "``" not in text and ":mod:`" not in text and ":class:`" not in text, path.name


def test_the_agent_page_lists_every_agent_with_its_parameters():
    maker = load(DOCS / "make_agent_page.py")
    assert (DOCS / "agents.md").read_text() == maker.page(), "run python docs/make_agent_page.py"
    assert "`h_c=0.02`" in maker.page() and "| `tracker` | scripted bot |" in maker.page()


def test_the_deep_fixes_comparisons_are_what_compare_py_prints():
    """studies/compare.py recomputes the history's tests across deep runs from committed JSONs; its output is
    committed."""
    folder = DOCS / "results" / "deep-fixes"
    compare = load(DOCS.parent / "studies" / "compare.py")
    assert compare.report() == (folder / "compare.md").read_text(), (
        "run python studies/compare.py > docs/results/deep-fixes/compare.md"
    )


def test_the_cli_page_is_the_parsers_help():
    maker = load(DOCS / "make_cli_page.py")
    assert (DOCS / "cli.md").read_text() == maker.page(), "run python docs/make_cli_page.py"
    assert "## check" in maker.page() and "--keep-other-files" in maker.page()
