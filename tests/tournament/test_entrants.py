import numpy as np
import pytest
from gymnasium import spaces

import aemadm_arena.agents as agents
from aemadm_arena.errors import ArgumentValueError
from aemadm_arena.tournament import EntrantError, parse_entrants, parse_spec

OBS, ACT = spaces.Discrete(320), spaces.Discrete(4)


def test_a_name_with_parameters_parses_values_by_type():
    e = parse_spec("epsilon-greedy:epsilon=0.1:alpha=0.2:rule=sarsa:learn=false")
    assert e.label == "epsilon-greedy:epsilon=0.1:alpha=0.2:rule=sarsa:learn=false"
    assert dict(e.params) == {"epsilon": 0.1, "alpha": 0.2, "rule": "sarsa"} and e.learn is False
    assert dict(parse_spec("ae-madm:power=2").params) == {"power": 2}


def test_every_copy_is_its_own_agent_seeded_by_its_robot():
    e = parse_spec("epsilon-greedy")
    a, b = e.build(OBS, ACT, seed=1), e.build(OBS, ACT, seed=2)
    a.q[0, 0] = 5.0
    assert b.q[0, 0] == 0.0 and a.seed == 1 and b.seed == 2


def test_a_checkpoint_entrant_starts_from_its_tables(tmp_path):
    trained = agents.make("ae", OBS, ACT, seed=0)
    trained.q[3] = [1.0, 2.0, 3.0, 4.0]
    trained.save(tmp_path / "ae.npz")
    e = parse_spec(str(tmp_path / "ae.npz"))
    assert e.agent == "ae" and e.checkpoint_sha256 is not None
    copy = e.build(OBS, ACT, seed=9)
    np.testing.assert_array_equal(copy.q[3], [1.0, 2.0, 3.0, 4.0])
    with pytest.raises(EntrantError, match="checkpoint's observation_space is Discrete\\(320\\), the arena's"):
        e.build(spaces.Discrete(10), ACT, seed=0)


def test_a_toml_file_names_its_entrants(tmp_path):
    agents.make("ae", OBS, ACT, seed=0).save(tmp_path / "ae.npz")
    (tmp_path / "e.toml").write_text(
        '[fast]\nagent = "epsilon-greedy"\nalpha = 0.5\n\n[frozen]\ncheckpoint = "ae.npz"\nlearn = false\n'
    )
    fast, frozen = parse_entrants(None, tmp_path / "e.toml")
    assert (fast.label, fast.agent, dict(fast.params)) == ("fast", "epsilon-greedy", {"alpha": 0.5})
    assert (frozen.label, frozen.learn, frozen.agent) == ("frozen", False, "ae")


@pytest.mark.parametrize(
    ("spec", "message"),
    [
        ("ae-mad", "unknown agent 'ae-mad'; did you mean 'ae-madm'"),
        ("epsilon-greedy:temperature=2", "takes no parameter 'temperature' \\(it takes: .*epsilon"),
        ("epsilon-greedy:epsilon=2", "epsilon must lie in"),
        ("epsilon-greedy:epsilon", "parameters are written key=value"),
        ("tracker:speed=3", "takes: none"),
        ("missing.npz", "checkpoint file 'missing.npz' does not exist"),
        ("ae:learn=maybe", "learn must be true or false"),
    ],
)
def test_bad_specs_say_what_is_allowed(spec, message):
    with pytest.raises(EntrantError, match=message):
        parse_spec(spec)


def test_duplicate_labels_and_bad_files(tmp_path):
    with pytest.raises(EntrantError, match="label 'ae' is used twice"):
        parse_entrants("ae,ae")
    (tmp_path / "bad.toml").write_text("[x\n")
    with pytest.raises(EntrantError, match="not valid TOML"):
        parse_entrants(None, tmp_path / "bad.toml")
    (tmp_path / "junk.npz").write_bytes(b"not a zip")
    with pytest.raises(EntrantError, match=r"junk\.npz"):
        parse_spec(str(tmp_path / "junk.npz"))


def test_a_vector_policy_of_longer_rounds_fits_shorter_ones_not_the_reverse():
    from aemadm_arena.envs import tank_arena_v0
    from aemadm_arena.tournament.entrants import _fits

    long, short = (
        tank_arena_v0.parallel_env(obs_type="vector", action_type="full", max_cycles=n).observation_space("blue_0")
        for n in (2000, 1000)
    )
    assert long != short  # the energy bound grows with max_cycles
    assert _fits(short, long) and not _fits(long, short)
    paper = tank_arena_v0.parallel_env().observation_space("blue_0")
    assert not _fits(paper, long)


def test_a_scripted_bot_never_learns_and_says_so():
    (bot,) = parse_entrants("tracker")
    assert not bot.learn and bot.describe()["learn"] is False
    with pytest.raises(EntrantError, match="tracker is a scripted bot; learn=true is not possible"):
        parse_entrants("tracker:learn=true")


def test_a_reference_spec_resolves_to_the_shipped_policy_frozen():
    from aemadm_arena.tournament.entrants import REFERENCE_POLICIES, reference_path, resolve_spec

    for name in REFERENCE_POLICIES:
        entrant = resolve_spec(f"reference:{name}")
        assert entrant.label == f"reference:{name}" and entrant.learn is False
        assert entrant.checkpoint == str(reference_path(name))
    assert resolve_spec("tracker") == parse_spec("tracker")
    with pytest.raises(ArgumentValueError, match="unknown reference policy 'nobody'"):
        resolve_spec("reference:nobody")
