"""The pages in a real browser: headless Chromium (Debian's ``chromium`` and ``chromium-driver``) driven by
Selenium, every page opened from ``file://``.

Skipped where Chromium is not installed, except under ``.ci/run`` (``AEMADM_REQUIRE_BROWSER=1``), which
installs it and must not skip (the ``chromium`` fixture, tests/conftest.py).
"""

import json
import shutil

import numpy as np
import pytest

from aemadm_arena.tournament import read_store

from .conftest import HOSTILE

webdriver = pytest.importorskip("selenium.webdriver")
from selenium.webdriver.common.by import By  # noqa: E402
from selenium.webdriver.common.keys import Keys  # noqa: E402


@pytest.fixture(scope="module")
def browser(chromium):
    driver = chromium()
    yield driver
    driver.quit()


def _open(browser, path):
    browser.get(path.as_uri())
    assert browser.execute_script("return document.body.getAttribute('data-ready')") == "true"
    errors = [e for e in browser.get_log("browser") if e["level"] in ("SEVERE", "WARNING")]
    assert errors == []


def _board_rows(browser):
    rows = browser.find_elements(By.CSS_SELECTOR, "#leaderboard tbody tr")
    return [[td.text for td in row.find_elements(By.TAG_NAME, "td")] for row in rows]


def test_the_leaderboard_has_the_jsons_rows_and_values(browser, recorded):
    _, page = recorded
    _open(browser, page / "index.html")
    board = json.loads((page / "leaderboard.json").read_text())
    rows = _board_rows(browser)
    assert len(rows) == len(board["entrants"])
    for row, entrant in zip(rows, board["entrants"], strict=True):
        assert row[0] == str(entrant["rank"]) and row[1] == entrant["label"]
        assert row[3].startswith(f"{entrant['score_ratio_per_robot']['mean']:.3f}")
        assert row[5] == str(entrant["wins"]) and row[7] == str(entrant["losses"])
    assert HOSTILE in [r[1] for r in rows]  # shown as text ...
    assert browser.title.startswith("Tournament")  # ... and never run: its onerror would set the title


def test_sorting_by_a_column_reorders_the_table(browser, recorded):
    _, page = recorded
    _open(browser, page / "index.html")
    button = browser.find_element(By.CSS_SELECTOR, '#leaderboard th[data-key="losses"] button')
    button.click()
    losses = [int(r[7]) for r in _board_rows(browser)]
    assert losses == sorted(losses, reverse=True)
    button = browser.find_element(By.CSS_SELECTOR, '#leaderboard th[data-key="losses"] button')
    button.send_keys(Keys.ENTER)  # keyboard-operable
    losses = [int(r[7]) for r in _board_rows(browser)]
    assert losses == sorted(losses)
    header = browser.find_element(By.CSS_SELECTOR, '#leaderboard th[data-key="losses"]')
    assert header.get_attribute("aria-sort") == "ascending"
    focused = browser.switch_to.active_element  # the focus stays on the column's button: Enter sorts again
    assert focused.tag_name == "button" and focused.text == "losses"
    focused.send_keys(Keys.ENTER)
    assert [int(r[7]) for r in _board_rows(browser)] == sorted(losses, reverse=True)


def test_the_leaderboard_fits_a_1400_pixel_window_without_a_horizontal_scroll(browser, recorded):
    _, page = recorded
    browser.set_window_size(1400, 1000)
    try:
        _open(browser, page / "index.html")
        scroll = browser.execute_script(
            "const s = document.getElementById('leaderboard').parentElement; return [s.scrollWidth, s.clientWidth];"
        )
        assert scroll[0] <= scroll[1], scroll
    finally:
        browser.set_window_size(1300, 1000)


def test_replay_titles_say_who_played_and_a_standalone_replay_has_no_link_to_itself(recorded, tmp_path, browser):
    from aemadm_arena.report import replay_page
    from aemadm_arena.tournament.runner import replays_folder

    db, page = recorded
    titles = [p.read_text().split("<title>")[1].split("</title>")[0] for p in (page / "replays").glob("*.html")]
    assert titles and all(" (blue) vs " in t and " (red), seed " in t and "[" not in t for t in titles)
    alone = replay_page(next(replays_folder(db).glob("*.json")), tmp_path / "alone")
    _open(browser, alone)
    assert browser.find_elements(By.LINK_TEXT, "back to the results") == []


def _deuteranopia(rgb):
    """Machado et al. (2009) deuteranopia at severity 1, on linear RGB."""
    matrix = np.array(
        [[0.367322, 0.860646, -0.227968], [0.280085, 0.672501, 0.047413], [-0.011820, 0.042940, 0.968881]]
    )
    linear = (np.asarray(rgb) / 255.0) ** 2.2
    return np.clip(matrix @ linear, 0, 1) ** (1 / 2.2) * 255


def test_the_cross_table_heat_map_survives_colour_blindness(browser, recorded):
    _, page = recorded
    _open(browser, page / "index.html")
    cells = browser.find_elements(By.CSS_SELECTOR, "#cross-table td.heat")
    values = [float(c.get_attribute("data-value")) for c in cells]
    colours = [browser.execute_script("return getComputedStyle(arguments[0]).backgroundColor", c) for c in cells]
    rgb = [[int(v) for v in c[c.index("(") + 1 : c.index(")")].split(",")[:3]] for c in colours]
    low, high = rgb[int(np.argmin(values))], rgb[int(np.argmax(values))]
    assert max(values) - min(values) > 0.05
    seen = np.linalg.norm(_deuteranopia(low) - _deuteranopia(high))
    assert seen > 0.25 * 255 * np.sqrt(3) * (max(values) - min(values))  # still told apart, in proportion


def test_a_replay_plays_and_ends_on_the_stored_scores(browser, recorded):
    db, page = recorded
    _open(browser, page / "index.html")
    link = browser.find_element(By.CSS_SELECTOR, "#matches a")
    match = browser.execute_script(
        "return JSON.parse(document.getElementById('report-data').textContent).matches.find(m => m.replay).key"
    )
    link.click()
    assert browser.execute_script("return document.body.getAttribute('data-ready')") == "true"
    assert [e for e in browser.get_log("browser") if e["level"] == "SEVERE"] == []
    canvas = browser.find_element(By.ID, "arena")
    first = browser.execute_script("return arguments[0].toDataURL()", canvas)
    for _ in range(10):
        browser.find_element(By.ID, "forward").click()
    assert browser.execute_script("return document.body.getAttribute('data-frame')") == "10"
    assert browser.execute_script("return arguments[0].toDataURL()", canvas) != first
    browser.find_element(By.ID, "end").click()
    shown = [
        float(r.find_elements(By.TAG_NAME, "td")[3].text) for r in browser.find_elements(By.CSS_SELECTOR, "#robots tr")
    ]
    stored = [r for r in read_store(db).rounds if r["match_key"] == match and r["round"] == 0]
    assert shown == [round(r["total"], 1) for r in stored]
    browser.find_element(By.TAG_NAME, "body").send_keys(Keys.SPACE)  # Space plays (from the start again)
    assert browser.find_element(By.ID, "play").get_attribute("aria-pressed") == "true"


def test_the_evaluation_page_opens_clean(browser, tmp_path):
    from aemadm_arena.cli import main

    out = tmp_path / "eval"
    assert (
        main(["evaluate", "tracker", "--quick", "--scenarios", "duel-spinner", "--workers", "1", "--out", str(out)])
        == 0
    )
    _open(browser, out / "index.html")
    data = json.loads((out / "evaluation.json").read_text())
    row = browser.find_element(By.CSS_SELECTOR, "#scenarios tr:nth-child(2)").text
    assert row.startswith("duel-spinner") and f"{data['scenarios'][0]['score_ratio']['value']:.3f}" in row


def test_a_store_with_an_entrant_yet_to_play_opens_clean(browser, recorded, tmp_path):
    import sqlite3

    from aemadm_arena.report import tournament_page

    db, _ = recorded
    partial = tmp_path / "partial.sqlite"
    shutil.copy(db, partial)
    with sqlite3.connect(partial) as con:  # keep one match: the third entrant has not played yet
        (keep,) = con.execute("SELECT match_key FROM matches ORDER BY rowid LIMIT 1").fetchone()
        for table in ("rounds", "matches"):
            con.execute(f"DELETE FROM {table} WHERE match_key != ?", (keep,))
    page = tournament_page(partial, tmp_path / "page")
    _open(browser, page)
    rows = _board_rows(browser)
    assert len(rows) == 3 and rows[-1][0] == "-" and rows[-1][2].startswith("-")
    assert "no match yet, so no rating" in browser.find_element(By.CSS_SELECTOR, "[data-role=comparability]").text


def test_a_page_that_never_finishes_loading_fails_instead_of_hanging(chromium, tmp_path):
    import time

    from selenium.common.exceptions import TimeoutException, WebDriverException

    hang = tmp_path / "hang.html"
    hang.write_text("<!doctype html><script>for (;;) {}</script>")
    driver = chromium(timeout=3)  # its own browser: the hung page's renderer goes with it
    start = time.monotonic()
    try:
        # chromedriver's page-load timeout, nearly always; on a loaded machine chromium has handed the page
        # back instead, never loaded. Nothing more is asked of the hung page: a script run on it then blocked
        # for 600 s (chromedriver's 120 s read timeout, retried) in a fresh-clone CI run
        driver.get(hang.as_uri())
    except (TimeoutException, WebDriverException):
        pass
    finally:
        elapsed = time.monotonic() - start
        driver.quit()
    assert elapsed < 30
