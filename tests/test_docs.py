import importlib.util
import json
from pathlib import Path

DOCS = Path(__file__).parent.parent / "docs"


def load_page_maker():
    spec = importlib.util.spec_from_file_location("make_env_pages", DOCS / "make_env_pages.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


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
        short = env_id.split("/")[1].replace("tank_arena-v0", "tank_arena_v0")
        assert short in documented, env_id


def test_readme_starts_with_the_two_commands():
    lines = (DOCS.parent / "README.md").read_text().splitlines()
    block = lines[lines.index("```bash") + 1 : lines.index("```bash") + 3]
    assert block[0].startswith("make demo") and block[1].startswith("make test")
    assert "make test" in (DOCS.parent / ".ci" / "run").read_text()


def test_results_tables_match_the_benchmark_json():
    spec = importlib.util.spec_from_file_location("make_benchmark_tables", DOCS / "make_benchmark_tables.py")
    maker = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(maker)
    results = (DOCS / "RESULTS.md").read_text()
    for name, make in maker.SECTIONS.values():
        data = json.loads((DOCS / "benchmarks" / f"{name}.json").read_text())
        assert make(data) in results, f"run python docs/make_benchmark_tables.py ({name})"


def test_results_sections_are_the_reproductions_own_reports():
    spec = importlib.util.spec_from_file_location("make_results", DOCS / "make_results.py")
    maker = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(maker)
    results = (DOCS / "RESULTS.md").read_text()
    for name in maker.REPORTS:
        body = maker.section(name)
        if body is not None:
            assert f"<!-- reproduce:{name} -->\n{body}\n<!-- /reproduce:{name} -->" in results, (
                f"run python docs/make_results.py ({name})"
            )
            assert "Smoke run" not in body, f"docs/results/{name} holds a --quick run"
    searched = set((DOCS / "results" / "search").glob("*/*.md"))
    known = {maker.search_folder(a, stage) / f"{stage}.md" for a in maker.SEARCHES for stage in maker.STAGES}
    assert searched <= known, f"docs/results/search holds {sorted(map(str, searched - known))}: make_results.py skips"
    for algorithm in maker.SEARCHES:
        for stage in maker.STAGES:
            body = maker.search_section(algorithm, stage)
            if body is None:
                continue
            assert f"<!-- {stage}:{algorithm} -->\n{body}\n<!-- /{stage}:{algorithm} -->" in results, (
                f"run python docs/make_results.py ({stage} {algorithm})"
            )
            assert "Smoke run" not in body, f"{stage} {algorithm}: a --quick run"
    section = maker.reference_section()
    assert f"<!-- reference-table -->\n{section}\n<!-- /reference-table -->" in results, (
        "run python docs/make_results.py (the reference table)"
    )


def test_env_pages_carry_no_raw_rest_markup():
    for path in (DOCS / "envs").glob("*.md"):
        text = path.read_text().replace("```", "")
        assert "``" not in text and ":mod:`" not in text and ":class:`" not in text, path.name


def test_the_agent_page_lists_every_agent_with_its_parameters():
    spec = importlib.util.spec_from_file_location("make_agent_page", DOCS / "make_agent_page.py")
    maker = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(maker)
    assert (DOCS / "agents.md").read_text() == maker.page(), "run python docs/make_agent_page.py"
    assert "`h_c=0.02`" in maker.page() and "| `tracker` | scripted bot |" in maker.page()


def test_the_deep_fixes_comparisons_are_what_compare_py_prints():
    """compare.py recomputes RESULTS' tests across deep runs from committed JSONs; its output is committed."""
    folder = DOCS / "results" / "deep-fixes"
    spec = importlib.util.spec_from_file_location("compare", folder / "compare.py")
    compare = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(compare)
    assert compare.report() == (folder / "compare.md").read_text(), (
        "run python docs/results/deep-fixes/compare.py > docs/results/deep-fixes/compare.md"
    )
