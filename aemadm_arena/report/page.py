"""Static result pages: one ``index.html`` per tournament store or evaluation, with match replays.

A page works offline from ``file://``: its script, style and data are inline (no CDN, no ``fetch``), and
each replay is a page of its own beside it (``replays/NAME.html``) holding its round data inline. The
numbers shown are the JSON's: the page embeds the leaderboard (or evaluation) JSON that is also written
beside it (``leaderboard.json``, ``evaluation.json``) and only lays it out. Embedded JSON has ``<``, ``>``
and ``&`` escaped, and labels reach the page as text only, so no entrant's name can become markup.

A folder is written whole or not at all (:func:`aemadm_arena.outputs.write_folder`); every replay is
checked (:func:`~aemadm_arena.envs.tank_arena.replay.load_replay`) before anything is written.
"""

from __future__ import annotations

import hashlib
import html
import json
import platform
from collections.abc import Mapping
from importlib import resources
from pathlib import Path
from typing import Any

import aemadm_arena
from aemadm_arena.envs.tank_arena.replay import Replay, load_replay
from aemadm_arena.outputs import check_output_folder, write_folder
from aemadm_arena.tournament.records import TournamentRecord

__all__ = ["evaluation_page", "replay_page", "reproduction_page", "tournament_page", "versions"]


def _asset(name: str) -> str:
    return (resources.files("aemadm_arena.report") / "assets" / name).read_text()


def _embedded(data: Any) -> str:
    """JSON safe inside a ``<script type="application/json">``: no ``</script>`` can close it early."""
    text = json.dumps(data, sort_keys=True, allow_nan=False, separators=(",", ":"))
    return text.replace("&", "\\u0026").replace("<", "\\u003c").replace(">", "\\u003e")


def versions() -> dict[str, str]:
    """The versions a page was made with."""
    import numpy

    return {"aemadm-arena": aemadm_arena.__version__, "python": platform.python_version(), "numpy": numpy.__version__}


def _document(title: str, body: str, data_id: str, data: Any, script: str) -> str:
    return (
        '<!DOCTYPE html>\n<html lang="en">\n<head>\n<meta charset="utf-8">\n'
        '<meta name="viewport" content="width=device-width, initial-scale=1">\n'
        f"<title>{html.escape(title)}</title>\n<style>\n{_asset('report.css')}</style>\n</head>\n<body>\n"
        f"{body}\n"
        f'<script type="application/json" id="{data_id}">{_embedded(data)}</script>\n'
        f"<script>\n{_asset(script)}</script>\n</body>\n</html>\n"
    )


def _config_section(config: Mapping[str, Any], made_with: dict[str, str]) -> str:
    return (
        "<h2>Configuration and versions</h2>\n"
        f"<pre>{html.escape(json.dumps(config, indent=2, sort_keys=True))}</pre>\n"
        f'<p class="note">Made with {html.escape(", ".join(f"{k} {v}" for k, v in made_with.items()))}.</p>'
    )


def _tournament_body(title: str, config: TournamentRecord, made_with: dict[str, str], notes: list[str]) -> str:
    shown = "".join(f'<p class="note" data-role="comparability">{html.escape(note)}</p>\n' for note in notes)
    return f"""<header>
<h1>{html.escape(title)}</h1>
<p class="note">Every number on this page is the leaderboard JSON's (<a href="leaderboard.json">leaderboard.json</a>,
the same as <code>aemadm-arena leaderboard --format json</code>). Ratings: Elo from a Bradley-Terry fit of every
round's score share per robot, with a side term, mean 0 in each connected group, 95% bootstrap intervals. Score
ratio per robot: 0.5 is an even fight.</p>
</header>
<main>
<h2 id="leaderboard-title">Leaderboard</h2>
<p class="note">Sort by any column with its button (Enter or Space on the focused header).</p>
{shown}<div class="scroll"><table id="leaderboard" aria-labelledby="leaderboard-title"></table></div>
<h2 id="cross-title">Cross table</h2>
<p class="note">The row's score ratio per robot against the column (both sides pooled); orange: the row scored
less, blue: more; hover a cell for its interval and rounds.</p>
<div class="scroll"><table id="cross-table" aria-labelledby="cross-title"></table></div>
<h2>Score ratio per session</h2>
<figure id="sessions"><figcaption>Each entrant's score ratio per robot in each session of rounds, the mean
over its matches (the paper's Figs 5, 6, 11, 12).</figcaption></figure>
<h2>Fluctuation</h2>
<figure id="fluctuation"><figcaption>The change of the score ratio from one session to the next (the paper's
Figs 7-8).</figcaption></figure>
<h2 id="matches-title">Matches</h2>
<div class="scroll"><table id="matches" aria-labelledby="matches-title"></table></div>
{_config_section(config, made_with)}
</main>"""


def _replay_title(replay: Replay, fallback: str) -> str:
    """A replay's title in words: who played on which side, and the match's seed (its key is JSON)."""
    robots = replay["robots"]
    blue = next((r["entrant"] for r in robots if r["side"] == "blue"), "?")
    red = next((r["entrant"] for r in robots if r["side"] == "red"), "?")
    try:
        seed = json.loads(replay["rounds"][0]["match"])[2]
    except (ValueError, IndexError, KeyError, TypeError):
        return f"Replay: {blue} (blue) vs {red} (red), {fallback}"
    return f"Replay: {blue} (blue) vs {red} (red), seed {seed}"


def _replay_body(title: str, *, standalone: bool = False) -> str:
    back = "" if standalone else '<a href="../index.html">back to the results</a>. '
    return f"""<header><h1>{html.escape(title)}</h1>
<p class="note">{back}Keys: Space plays or pauses, the arrows step.</p></header>
<main>
<div class="controls">
<label>round <select id="round"></select></label>
<button type="button" id="play" aria-pressed="false">play</button>
<button type="button" id="back" aria-label="one step back">&#9664; step</button>
<button type="button" id="forward" aria-label="one step forward">step &#9654;</button>
<button type="button" id="end">end</button>
<label>speed <select id="speed"><option value="0.5">0.5x</option><option value="1" selected>1x</option>
<option value="2">2x</option><option value="4">4x</option></select></label>
<label>step <input type="range" id="scrub" min="0" max="0" value="0"></label>
<span id="status" role="status"></span>
</div>
<div class="player">
<canvas id="arena" role="img" aria-label="the arena"></canvas>
<table aria-label="robots"><thead><tr><th>robot</th><th>entrant</th><th>energy</th><th>score</th></tr></thead>
<tbody id="robots"></tbody></table>
</div>
</main>"""


def _replay_name(replay: Replay) -> str:
    match = replay["rounds"][0]["match"] if replay["rounds"] else ""
    return hashlib.sha256(match.encode()).hexdigest()[:16]


def _load_replays(paths: list[Path]) -> list[Replay]:
    return [load_replay(p) for p in sorted(paths)]


def tournament_page(db: str | Path, out: str | Path, *, replays: list[Path] | None = None) -> Path:
    """Write ``out/index.html`` (and ``leaderboard.json``, ``replays/*.html``) for the store at ``db``;
    ``replays`` defaults to the store's ``DB.replays/*.json``. Returns the page's path."""
    from aemadm_arena.tournament import leaderboard, read_store
    from aemadm_arena.tournament.leaderboard import NEEDED
    from aemadm_arena.tournament.render import comparability_notes
    from aemadm_arena.tournament.runner import replays_folder

    out = check_output_folder(out)
    stored = read_store(db, columns=NEEDED)
    computed = leaderboard(stored.config, stored.rounds)
    board = computed.to_json()
    if replays is None:
        folder = replays_folder(db)
        replays = sorted(folder.glob("*.json")) if folder.is_dir() else []
    loaded = _load_replays(replays)
    by_match = {r["rounds"][0]["match"]: r for r in loaded if r["rounds"]}
    matches = [
        {
            "key": m["match_key"],
            "blue": m["blue"],
            "red": m["red"],
            "seed": m["seed_index"],
            "rounds": m["rounds"],
            "recorded": len(by_match[m["match_key"]]["rounds"]) if m["match_key"] in by_match else 0,
            "replay": f"replays/{_replay_name(by_match[m['match_key']])}.html" if m["match_key"] in by_match else None,
        }
        for m in stored.matches
    ]
    made_with = versions()
    title = f"Tournament: {Path(db).name}"
    page = _document(
        title,
        _tournament_body(title, stored.config, made_with, comparability_notes(computed)),
        "report-data",
        {"board": board, "matches": matches, "versions": made_with},
        "report.js",
    )

    def fill(staged: Path) -> None:
        (staged / "index.html").write_text(page)
        (staged / "leaderboard.json").write_text(json.dumps(board, indent=2, sort_keys=True, allow_nan=False) + "\n")
        if by_match:
            (staged / "replays").mkdir()
        for replay in by_match.values():
            title = _replay_title(replay, "a recorded match")
            (staged / "replays" / f"{_replay_name(replay)}.html").write_text(
                _document(title, _replay_body(title), "replay-data", replay, "replay.js")
            )

    write_folder(out, fill)
    return out / "index.html"


def replay_page(replay_file: str | Path, out: str | Path) -> Path:
    """Write a single replay file (``watch --record``) as ``out/index.html``."""
    out = check_output_folder(out)
    replay = load_replay(replay_file)
    title = _replay_title(replay, Path(replay_file).name)
    page = _document(title, _replay_body(title, standalone=True), "replay-data", replay, "replay.js")
    write_folder(out, lambda staged: (staged / "index.html").write_text(page))
    return out / "index.html"


def evaluation_page(data: Mapping[str, Any], staged: Path) -> None:
    """Write an evaluation's ``index.html`` into ``staged`` (beside its evaluation.json)."""
    made_with = versions()
    title = f"{data['entrant']['label']} on {data['suite']}" + (" (smoke run)" if data["quick"] else "")
    body = f"""<header><h1>{html.escape(title)}</h1>
<p class="note">Every number is evaluation.json's. Score: the per-robot score ratio over a run (0.5 = an even fight),
mean over runs with a 95% stratified-bootstrap interval; over the suite, rliable's aggregates.</p></header>
<main>
<h2 id="scenarios-title">Scenarios</h2>
<div class="scroll"><table id="scenarios" aria-labelledby="scenarios-title"></table></div>
<h2 id="aggregates-title">Over the suite</h2>
<div class="scroll"><table id="aggregates" aria-labelledby="aggregates-title"></table></div>
<h2 id="against-title">Against earlier agents</h2>
<div class="scroll"><table id="against" aria-labelledby="against-title"></table></div>
<p><img src="evaluation.png" alt="Each scenario's score ratio with its 95% interval, and the suite's IQM, mean and
median; the tables above give the same numbers." style="max-width:100%"></p>
{_config_section({k: data[k] for k in ("suite", "protocol", "seed", "quick", "entrant")}, made_with)}
</main>"""
    (staged / "index.html").write_text(_document(title, body, "evaluation-data", data, "evaluation.js"))


def reproduction_page(staged: Path, name: str, report: str) -> None:
    """Write a reproduction's ``index.html`` into ``staged`` (beside ``NAME.json``, ``NAME.md`` and its
    figures): the markdown report as a page, its figures with their text alternatives."""
    from aemadm_arena.report.markdown import to_html

    made_with = versions()
    title = f"aemadm-arena reproduce {name}"
    body = (
        f'<header><h1>{html.escape(title)}</h1>\n<p class="note">The report as written to '
        f'<a href="{name}.md">{name}.md</a>; every number is <a href="{name}.json">{name}.json</a>\'s.</p></header>\n'
        f'<main>\n{to_html(report)}\n<p class="note">Made with '
        f"{html.escape(', '.join(f'{k} {v}' for k, v in made_with.items()))}.</p>\n</main>"
    )
    (staged / "index.html").write_text(_document(title, body, "report-data", {"name": name}, "static.js"))
