"""The results store: one SQLite file (stdlib ``sqlite3``, WAL), written only by the parent process.

Tables (:mod:`.schema`, generated from the round record :class:`RoundRow`): ``meta`` (``app``,
``schema_version`` and the tournament's ``config`` as canonical JSON), ``matches`` (one row per finished
match, with its round count and its digests) and ``rounds`` (one row per round and robot: each round is
stored once, and the SQL a user writes reads what the leaderboard reads). Each finished match is one
transaction (:mod:`.writer`), so a run killed at any moment leaves every finished match whole and no partial
one; rerunning the same command skips the finished matches.

Every read (:mod:`.reader`) checks each match against the configuration (its rounds numbered 0.. in
order, as many as the configuration says, every robot in every round) and each column it reads against
that column's digest (:mod:`.integrity`), and refuses a store whose rounds were edited, deleted or added,
with one line naming the match and the edited columns. The tournament command checks every column and
replays such matches instead (it says how many). A file whose creation did not finish (an SQLite file with
no tables, as a full disk leaves) is made anew by the next run. The digest is an integrity check, not a
security boundary: it catches damage, a truncated write and a hand edit, not a forger who recomputes it.

A store grows into a ladder: opened with a configuration that only adds entrants or opponents to the
stored one (every stored entrant unchanged), it takes the new configuration, and the runner plays only the
pairings not yet played (match keys name the entrants, so the old matches are those of a fresh run of the
full list).

Refused with :class:`StoreError`, the file left as it was: a path that is a directory, a file that is not
SQLite or not ours, another schema version, a store made by another tournament configuration (the message
lists what differs), a file or folder this process may not write, and a store another process is running
(an exclusive ``flock`` on the file, which the OS releases when that process dies, even by SIGKILL).

Schema 4 (this one) stores each round once and digests every column; stores of schema 2 and 3 are read
with their own check (one digest of the seven columns the leaderboard reads) and upgraded to 4 when a
tournament next opens them (schema 3's ``packed`` copy of the numbers is dropped then).
"""

from aemadm_arena.tournament.store.reader import Packed, Rounds, StoreContents, read_store
from aemadm_arena.tournament.store.schema import ROUND_COLUMNS, SCHEMA, SCHEMA_VERSION, RoundRow, StoreError
from aemadm_arena.tournament.store.writer import Store

__all__ = [
    "ROUND_COLUMNS",
    "SCHEMA",
    "SCHEMA_VERSION",
    "Packed",
    "RoundRow",
    "Rounds",
    "Store",
    "StoreContents",
    "StoreError",
    "read_store",
]
