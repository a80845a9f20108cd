import sqlite3

import pytest

from aemadm_arena.tournament import Store, StoreError, read_store

CONFIG = {"entrants": ["a", "b"], "rounds": 3}
ROW = {
    "round": 0, "robot": "blue_0", "side": "blue", "entrant": "a", "survival": 50.0, "last_survivor": 10.0,
    "bullet_damage": 1.0, "bullet_kill": 0.0, "ram_damage": 0.0, "ram_kill": 0.0, "total": 61.0,
    "damage_dealt": 1.0, "survived": True, "won": True, "length": 10, "epsilon": None,
}  # fmt: skip


def test_one_match_round_trips_and_a_reopen_resumes(tmp_path):
    db = tmp_path / "t.sqlite"
    with Store(db, CONFIG) as store:
        store.add_match("000-001-000", "a", "b", 0, 1.0, [ROW])
    with Store(db, CONFIG) as store:
        assert store.finished() == {"000-001-000"}
    config, matches, rounds = read_store(db)
    assert config == CONFIG and matches[0]["blue"] == "a" and rounds[0]["won"] is True


def test_another_configuration_is_refused_naming_what_differs(tmp_path):
    db = tmp_path / "t.sqlite"
    Store(db, CONFIG).close()
    before = db.read_bytes()
    with pytest.raises(StoreError, match="rounds: store has 3, this run 5"):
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
