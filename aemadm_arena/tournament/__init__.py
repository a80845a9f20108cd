"""Tournaments in the tank arena: entrants, matches, the SQLite store, backends, ratings, the leaderboard.

```python
from aemadm_arena.tournament import TournamentConfig, parse_entrants, run_tournament, read_store, leaderboard

config = TournamentConfig(tuple(parse_entrants("ae-madm,ae,madm")), tuple(parse_entrants("epsilon-greedy")), rounds=20)
run_tournament(config, "results/demo.sqlite", workers=2)
stored = read_store("results/demo.sqlite")
board = leaderboard(stored.config, stored.rounds)
```
"""

from aemadm_arena.tournament.entrants import (
    Entrant,
    EntrantError,
    EntrantPlayError,
    from_toml,
    parse_entrants,
    parse_spec,
)
from aemadm_arena.tournament.leaderboard import Leaderboard, leaderboard
from aemadm_arena.tournament.match import ArenaConfig, MatchSpec, play_match
from aemadm_arena.tournament.ratings import RatingFit, fit_ratings
from aemadm_arena.tournament.render import plot, render
from aemadm_arena.tournament.runner import BACKENDS, DEFAULT_DB, TournamentConfig, run_tournament, schedule
from aemadm_arena.tournament.sprt import SPRT, parse_sprt
from aemadm_arena.tournament.store import RoundRow, Rounds, Store, StoreContents, StoreError, read_store

__all__ = [
    "BACKENDS",
    "DEFAULT_DB",
    "SPRT",
    "ArenaConfig",
    "Entrant",
    "EntrantError",
    "EntrantPlayError",
    "Leaderboard",
    "MatchSpec",
    "RatingFit",
    "RoundRow",
    "Rounds",
    "Store",
    "StoreContents",
    "StoreError",
    "TournamentConfig",
    "fit_ratings",
    "from_toml",
    "leaderboard",
    "parse_entrants",
    "parse_spec",
    "parse_sprt",
    "play_match",
    "plot",
    "read_store",
    "render",
    "run_tournament",
    "schedule",
]
