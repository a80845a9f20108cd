"""The documentation site: built strictly, served on the loopback and opened in headless Chromium with nothing
loaded from the network, its code snippets run."""

import functools
import http.server
import re
import subprocess
import sys
import threading
from pathlib import Path

import pytest

ROOT = Path(__file__).parent.parent
DOCS = ROOT / "docs"
REPORTS = DOCS / "results"  # the generated reports: their code blocks are commands, not snippets to run


def nav_pages() -> list[str]:
    import yaml

    def walk(entries):
        for entry in entries:
            for value in entry.values():
                yield from walk(value) if isinstance(value, list) else [value]

    config = yaml.safe_load((ROOT / "mkdocs.yml").read_text())
    return list(walk(config["nav"]))


@pytest.fixture(scope="module")
def site(tmp_path_factory):
    pytest.importorskip("mkdocs")
    folder = tmp_path_factory.mktemp("site")
    done = subprocess.run(
        [sys.executable, "-m", "mkdocs", "build", "--strict", "--quiet", "--site-dir", str(folder)],
        cwd=ROOT,
        capture_output=True,
        text=True,
        env={"NO_MKDOCS_2_WARNING": "1", "PATH": "/usr/bin:/bin"},
    )
    assert done.returncode == 0, done.stderr
    handler = functools.partial(QuietHandler, directory=str(folder))
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    yield folder, f"http://127.0.0.1:{server.server_address[1]}"
    server.shutdown()
    server.server_close()


class QuietHandler(http.server.SimpleHTTPRequestHandler):
    def log_message(self, *_args):  # the test's output stays the test's
        pass


@pytest.fixture(scope="module")
def browser(chromium):
    driver = chromium()
    yield driver
    driver.quit()


def html_of(page: str) -> str:
    return re.sub(r"\.md$", ".html", page)


def test_every_page_opens_with_no_console_error_and_nothing_from_the_network(site, browser):
    _, origin = site
    for page in nav_pages():
        browser.get(f"{origin}/{html_of(page)}")
        errors = [e for e in browser.get_log("browser") if e["level"] == "SEVERE"]
        assert errors == [], (page, errors)
        loaded = browser.execute_script("return performance.getEntriesByType('resource').map(r => r.name)")
        assert all(url.startswith((origin, "data:", "blob:")) for url in loaded), (page, loaded)


def test_the_navigation_reaches_every_page(site, browser):
    from selenium.webdriver.common.by import By

    _, origin = site
    browser.get(f"{origin}/index.html")
    links = {a.get_attribute("href") for a in browser.find_elements(By.CSS_SELECTOR, "nav.md-nav--primary a")}
    reached = {href.split("#")[0].removeprefix(origin + "/") for href in links if href}
    for page in nav_pages():
        assert html_of(page) in reached, page


def test_the_search_box_finds_sprt_offline(site, browser):
    from selenium.webdriver.common.by import By
    from selenium.webdriver.support.ui import WebDriverWait

    _, origin = site
    browser.get(f"{origin}/index.html")
    box = browser.find_element(By.CSS_SELECTOR, "input.md-search__input")
    box.click()
    box.send_keys("SPRT")
    WebDriverWait(browser, 20).until(lambda b: b.find_elements(By.CSS_SELECTOR, ".md-search-result__item"))
    titles = " ".join(e.text for e in browser.find_elements(By.CSS_SELECTOR, ".md-search-result__item"))
    assert "Tournaments" in titles or "SPRT" in titles


def snippets() -> list[tuple[str, str]]:
    """Every ``python`` block of the site's own pages (an example file shown by inclusion is run by its test, a
    doctest block by pytest's --doctest-glob)."""
    found = []
    for page in sorted(DOCS.rglob("*.md")):
        if REPORTS in page.parents:
            continue
        for block in re.findall(r"```python\n(.*?)```", page.read_text(), flags=re.S):
            if "--8<--" not in block and not block.lstrip().startswith(">>>"):
                found.append((str(page.relative_to(ROOT)), block))
    return found


@pytest.mark.parametrize(("page", "code"), snippets(), ids=[f"{p}#{i}" for i, (p, _) in enumerate(snippets())])
def test_the_code_snippets_on_the_site_run(page, code, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # a snippet that saves a file saves it here
    exec(compile(code, page, "exec"), {"__name__": "__snippet__"})
