"""A small recorded tournament and its page, shared by the report tests."""

from pathlib import Path

import pytest

from aemadm_arena.report import tournament_page
from aemadm_arena.tournament import TournamentConfig, from_toml, run_tournament

HOSTILE = '<img src=x onerror="document.title=1">'
ENTRANTS = f"""[ae]
agent = "ae"

[tracker]
agent = "tracker"

['{HOSTILE}']
agent = "spinner"
"""


@pytest.fixture(scope="session")
def recorded(tmp_path_factory) -> tuple[Path, Path]:
    """(store, page folder): ae, tracker and an entrant whose label is markup, 6 rounds, 2 recorded."""
    folder = tmp_path_factory.mktemp("recorded")
    entrants = folder / "entrants.toml"
    entrants.write_text(ENTRANTS)
    config = TournamentConfig(tuple(from_toml(entrants)), rounds=6, seed=3)
    db = folder / "t.sqlite"
    run_tournament(config, db, progress=False, record=2)
    return db, tournament_page(db, folder / "page").parent
