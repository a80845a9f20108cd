import json
import sqlite3

import pytest

from aemadm_arena.tournament import Store, StoreError, read_store
from aemadm_arena.tournament.store import ROUND_COLUMNS, RoundRow

ENTRANT = {"agent": "walls", "checkpoint_sha256": None, "learn": True, "params": {}}
CONFIG = {
    "entrants": [ENTRANT | {"label": "a"}, ENTRANT | {"label": "b"}], "opponents": [],
    "arena": {"team_sizes": [1, 1], "formation": "line"}, "rounds": 1, "seeds": 1, "seed": 0,
}  # fmt: skip
ROW = {
    "round": 0, "robot": "blue_0", "side": "blue", "entrant": "a", "survival": 50.0, "last_survivor": 10.0,
    "bullet_damage": 1.0, "bullet_kill": 0.0, "ram_damage": 0.0, "ram_kill": 0.0, "total": 61.0,
    "damage_dealt": 1.0, "survived": True, "won": True, "length": 10, "epsilon": None,
}  # fmt: skip
RED = ROW | {"robot": "red_0", "side": "red", "entrant": "b", "total": 3.0, "survived": False, "won": False}


def _rows(dicts):
    return [RoundRow(**d) for d in dicts]


def test_one_match_round_trips_and_a_reopen_resumes(tmp_path):
    db = tmp_path / "t.sqlite"
    with Store(db, CONFIG) as store:
        store.add_match("000-001-000", "a", "b", 0, 1.0, _rows([ROW, RED]))
    with Store(db, CONFIG) as store:
        assert store.finished() == {"000-001-000"} and not store.replayed
    config, matches, rounds = read_store(db)
    assert config == CONFIG and matches[0]["blue"] == "a" and rounds[0]["won"] is True


def test_another_configuration_is_refused_naming_what_differs(tmp_path):
    db = tmp_path / "t.sqlite"
    Store(db, CONFIG).close()
    before = db.read_bytes()
    with pytest.raises(StoreError, match="rounds: store has 1, this run 5"):
        Store(db, {**CONFIG, "rounds": 5})
    assert db.read_bytes() == before


def test_a_second_process_on_the_same_store_is_refused(tmp_path):
    db = tmp_path / "t.sqlite"
    with Store(db, CONFIG), pytest.raises(StoreError, match="being run by another process"):
        Store(db, CONFIG)


def test_files_that_are_not_our_store_are_left_alone(tmp_path):
    with pytest.raises(StoreError, match="is a directory"):
        Store(tmp_path, CONFIG)
    junk = tmp_path / "junk.sqlite"
    junk.write_bytes(b"hello, not a database at all")
    with pytest.raises(StoreError, match="not an SQLite file"):
        Store(junk, CONFIG)
    assert junk.read_bytes() == b"hello, not a database at all"
    other = tmp_path / "other.sqlite"
    con = sqlite3.connect(other)
    con.execute("CREATE TABLE meta (key TEXT, value TEXT)")
    con.commit()
    con.close()
    before = other.read_bytes()
    with pytest.raises(StoreError, match="not an aemadm-arena store"):
        Store(other, CONFIG)
    assert other.read_bytes() == before
    with pytest.raises(StoreError, match="does not exist"):
        read_store(tmp_path / "none.sqlite")


def test_another_schema_version_is_refused(tmp_path):
    db = tmp_path / "t.sqlite"
    Store(db, CONFIG).close()
    con = sqlite3.connect(db)
    con.execute("UPDATE meta SET value = '99' WHERE key = 'schema_version'")
    con.commit()
    con.close()
    with pytest.raises(StoreError, match="schema version 99"):
        Store(db, CONFIG)


def _stored(tmp_path, rounds=2):
    db = tmp_path / "t.sqlite"
    config = {**CONFIG, "rounds": rounds}
    with Store(db, config) as store:
        for key in ("m1", "m2"):
            store.add_match(key, "a", "b", 0, 1.0, _rows([r | {"round": k} for k in range(rounds) for r in (ROW, RED)]))
    return db, config


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        ("UPDATE rounds SET total = 99 WHERE match_key = 'm1' AND robot = 'red_0'", "m1 does not match its digest"),
        ("UPDATE rounds SET won = 0 WHERE match_key = 'm2' AND round = 1", "m2 does not match its digest"),
        ("DELETE FROM rounds WHERE match_key = 'm1' AND round = 1", "m1 has 2 round rows, its match row says 2 rounds"),
        (f"INSERT INTO rounds ({', '.join(ROUND_COLUMNS)}) SELECT 'm3', {', '.join(ROUND_COLUMNS[1:])} FROM rounds "
         "WHERE match_key = 'm1'", "m3 has rounds but no match row"),
        ("UPDATE rounds SET bullet_damage = 2 WHERE match_key = 'm1' AND round = 0",
         r"m1 does not match its digest \(its rounds were edited: bullet_damage\)"),
        ("UPDATE rounds SET epsilon = 0.5 WHERE match_key = 'm2' AND robot = 'red_0'",
         r"m2 does not match its digest \(its rounds were edited: epsilon\)"),
        ("UPDATE rounds SET entrant = 'b' WHERE match_key = 'm1'", r"m1 does not match its digest \(its rounds "
         r"were edited: entrant\)"),
        ("UPDATE matches SET digest = 'x' WHERE match_key = 'm2'", "m2 has a digest that cannot be read"),
        ("UPDATE rounds SET round = 5 WHERE match_key = 'm2' AND round = 1", "m2 has its rounds out of order"),
        ("UPDATE meta SET value = replace(value, '\"rounds\":2', '\"rounds\":3') WHERE key = 'config'",
         "m1 has 2 rounds, the configuration plays 3"),
    ],
)  # fmt: skip
def test_a_tampered_store_is_refused_in_one_line_and_its_matches_are_replayed_by_the_tournament(
    tmp_path, edit, message
):
    db, _ = _stored(tmp_path)
    con = sqlite3.connect(db)
    con.execute(edit)
    con.commit()
    con.close()
    with pytest.raises(StoreError, match=f"is damaged: match {message}"):
        read_store(db)
    stored = json.loads(sqlite3.connect(db).execute("SELECT value FROM meta WHERE key = 'config'").fetchone()[0])
    with Store(db, stored) as store:  # the tournament's own open: the damaged matches go, to be replayed
        assert store.replayed and message.split()[0] in store.replayed
    read_store(db)  # sound again: what is left passed its checks


def test_a_store_whose_creation_did_not_finish_is_made_anew(tmp_path):
    db = tmp_path / "t.sqlite"
    con = sqlite3.connect(db)  # what a creation killed before its tables leaves: an SQLite file, no tables
    con.execute("PRAGMA journal_mode=WAL")
    con.execute("CREATE TABLE half (x)")
    con.execute("DROP TABLE half")
    con.commit()
    con.close()
    assert db.stat().st_size >= 4096
    with pytest.raises(StoreError, match="holds no tournament"):
        read_store(db)
    with Store(db, CONFIG) as store:
        store.add_match("m", "a", "b", 0, 1.0, _rows([ROW, RED]))
    assert len(read_store(db)[1]) == 1


@pytest.mark.parametrize("config", ['{"entrants": 5}', '{"entrants": [], "opponents": []}', "[1, 2]", "not json"])
def test_a_stored_configuration_that_is_not_a_tournament_is_one_line(tmp_path, config, capsys):
    from aemadm_arena.cli import main

    db, _ = _stored(tmp_path)
    con = sqlite3.connect(db)
    con.execute("UPDATE meta SET value = ? WHERE key = 'config'", (config,))
    con.commit()
    con.close()
    with pytest.raises(StoreError, match="its stored configuration is not a tournament's"):
        read_store(db)
    assert main(["leaderboard", "--db", str(db)]) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err and "stored configuration is not a tournament's" in err


def _board(db, **kwargs):
    from aemadm_arena.tournament import leaderboard, render

    config, _, rounds = read_store(db, **kwargs)
    return render(leaderboard(config, rounds), "json")


def _two_v_two(tmp_path):
    """A 2 v 2 store whose totals do not add up exactly in floating point, so sums in another order show."""
    db = tmp_path / "p.sqlite"
    config = {**CONFIG, "arena": {"team_sizes": [2, 2], "formation": "line"}, "rounds": 12}
    robots = [("blue_0", "blue", "a"), ("blue_1", "blue", "a"), ("red_0", "red", "b"), ("red_1", "red", "b")]
    with Store(db, config) as store:
        for key, (blue, red) in {"m1": ("a", "b"), "m2": ("b", "a")}.items():
            rows = [
                ROW
                | {"round": k, "robot": robot, "side": side, "entrant": blue if side == "blue" else red}
                | {"total": 0.1 * (k + 1) + 1e-3 * i + (1 / 3 if side == "red" else 0.7), "won": side == "red"}
                for k in range(12)
                for i, (robot, side, _) in enumerate(robots)
            ]
            store.add_match(key, blue, red, 0, 1.0, _rows(rows))
    return db


def test_the_leaderboard_reads_its_columns_packed_and_they_give_the_rows_board_byte_for_byte(tmp_path):
    from aemadm_arena.tournament.leaderboard import NEEDED

    db = _two_v_two(tmp_path)
    _, _, rounds = read_store(db, columns=NEEDED)
    assert rounds.packed is not None and len(rounds) == 2 * 12 * 4
    assert _board(db, columns=NEEDED) == _board(db)  # packed against every row read
    assert list(read_store(db, columns=NEEDED)[2]) == [
        {k: v for k, v in row.items() if k in NEEDED} for row in read_store(db)[2]
    ]


def _schema_3(db):
    """``db`` as schema 3 wrote it: a packed copy of the numbers, one SHA-256 over the leaderboard's columns."""
    from aemadm_arena.tournament.store.integrity import LEGACY_DIGESTED, legacy_digest

    con = sqlite3.connect(db)
    rows = con.execute(f"SELECT {', '.join(LEGACY_DIGESTED)} FROM rounds ORDER BY match_key, round, robot").fetchall()
    for key in {r[0] for r in rows}:
        mine = [r for r in rows if r[0] == key]
        columns = {c: [r[i] for r in mine] for i, c in enumerate(LEGACY_DIGESTED)}
        con.execute("UPDATE matches SET digest = ? WHERE match_key = ?", (legacy_digest(columns), key))
    con.execute("CREATE TABLE packed (match_key TEXT PRIMARY KEY, robots TEXT, totals BLOB, won BLOB)")
    con.execute("UPDATE meta SET value = '3' WHERE key = 'schema_version'")
    con.commit()
    con.close()


def test_a_schema_3_store_is_read_by_its_own_digest_and_upgraded_when_a_tournament_opens_it(tmp_path):
    from aemadm_arena.tournament.leaderboard import NEEDED

    db = _two_v_two(tmp_path)
    board = _board(db, columns=NEEDED)
    _schema_3(db)
    assert _board(db, columns=NEEDED) == board and _board(db) == board
    with Store(db, read_store(db)[0]) as store:
        assert not store.replayed
    con = sqlite3.connect(db)
    assert con.execute("SELECT value FROM meta WHERE key = 'schema_version'").fetchone() == ("4",)
    assert not con.execute("SELECT name FROM sqlite_master WHERE name = 'packed'").fetchall()
    con.execute("UPDATE rounds SET bullet_damage = 7 WHERE match_key = 'm1' AND round = 3")  # now every column
    con.commit()
    con.close()
    assert _board(db, columns=NEEDED) == board
    with pytest.raises(StoreError, match="m1 does not match its digest"):
        read_store(db)


def test_a_schema_3_match_edited_before_the_upgrade_is_replayed_not_blessed(tmp_path):
    db = _two_v_two(tmp_path)
    _schema_3(db)
    con = sqlite3.connect(db)
    con.execute("UPDATE rounds SET total = total + 1 WHERE match_key = 'm2' AND round = 0")
    con.commit()
    con.close()
    with pytest.raises(StoreError, match="m2 does not match its digest"):
        read_store(db)
    stored = json.loads(sqlite3.connect(db).execute("SELECT value FROM meta WHERE key = 'config'").fetchone()[0])
    with Store(db, stored) as store:
        assert list(store.replayed) == ["m2"]
    assert [m["match_key"] for m in read_store(db).matches] == ["m1"]


def test_the_rounds_table_is_generated_from_the_round_record():
    from aemadm_arena.envs.tank_arena.result import RobotResult
    from aemadm_arena.tournament.store import SCHEMA

    assert issubclass(RoundRow, RobotResult)  # a stored round is the env's robot result and what is added to it
    con = sqlite3.connect(":memory:")
    con.executescript(SCHEMA)
    table = {c[1]: (c[2], bool(c[3])) for c in con.execute("PRAGMA table_info(rounds)")}
    assert tuple(table) == ROUND_COLUMNS
    assert table["epsilon"] == ("REAL", False) and table["won"] == ("INTEGER", True)
    assert table["entrant"] == ("TEXT", True) and table["total"] == ("REAL", True)


def test_read_store_names_what_it_reads(tmp_path):
    db, config = _stored(tmp_path)
    stored = read_store(db)
    assert stored.config == config and [m["match_key"] for m in stored.matches] == ["m1", "m2"]
    assert len(stored.rounds) == 8 and stored.rounds[0]["entrant"] == "a"


def test_an_edited_round_row_is_refused_by_the_leaderboard_in_one_line(tmp_path, capsys):
    from aemadm_arena.cli import main
    from aemadm_arena.tournament.leaderboard import NEEDED

    db = _two_v_two(tmp_path)
    con = sqlite3.connect(db)
    con.execute("UPDATE rounds SET total = total + 1 WHERE match_key = 'm1' AND round = 0")
    con.commit()
    con.close()
    with pytest.raises(StoreError, match="is damaged: match m1 does not match its digest"):
        read_store(db, columns=NEEDED)
    assert main(["leaderboard", "--db", str(db)]) == 2
    assert "m1 does not match its digest (its rounds were edited: total)" in capsys.readouterr().err


@pytest.fixture
def read_only_copy(tmp_path):
    """A finished store, alone (no -wal, no -shm), on a read-only bind mount of its folder."""
    import shutil
    import subprocess

    source, mount = tmp_path / "source", tmp_path / "mount"
    source.mkdir()
    mount.mkdir()
    db, _ = _stored(tmp_path)
    shutil.copy(db, source / "t.sqlite")
    if subprocess.run(["mount", "--bind", "-o", "ro", str(source), str(mount)], capture_output=True).returncode:
        pytest.skip("a read-only bind mount needs root and mount(8)")
    yield mount / "t.sqlite"
    subprocess.run(["umount", str(mount)], check=True)


def test_a_store_on_read_only_media_is_readable(read_only_copy, capsys):
    from aemadm_arena.cli import main

    assert not (read_only_copy.parent / "t.sqlite-shm").exists()
    assert len(read_store(read_only_copy).matches) == 2
    assert main(["leaderboard", "--db", str(read_only_copy), "--format", "json"]) == 0
    assert '"cross_table"' in capsys.readouterr().out
