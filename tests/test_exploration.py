import itertools
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from aemadm_arena.exploration import (
    STRATEGIES,
    UCB1,
    VDBE,
    AdaptiveExploration,
    EpsilonDecreasing,
    EpsilonGreedy,
    Softmax,
    SoftmaxAnnealing,
    greedy_action,
    make_strategy,
    normalized_entropy,
)

ALL = sorted(STRATEGIES)


def draws(strategy, values, n=4000, seed=0, mask=None, state=0):
    rng = np.random.default_rng(seed)
    return np.bincount(
        [strategy.select(state, np.asarray(values, float), rng, mask) for _ in range(n)], minlength=len(values)
    )


def test_greedy_ties_are_broken_at_random():
    counts = np.bincount([greedy_action(np.zeros(3), np.random.default_rng(s), None) for s in range(600)], minlength=3)
    assert counts.min() > 150  # each of 3 tied actions about 200 times


@pytest.mark.parametrize("name", ALL)
def test_every_strategy_breaks_ties_on_a_fresh_table(name):
    counts = draws(make_strategy(name, 1, 2), [0.0, 0.0], n=400)
    assert counts.min() > 100


@pytest.mark.parametrize("name", ALL)
def test_every_strategy_honours_the_action_mask(name):
    strategy = make_strategy(name, 1, 4)
    counts = draws(strategy, [5.0, 0.0, 1.0, 0.0], n=500, mask=np.array([0, 1, 0, 1], dtype=np.int8))
    assert counts[0] == counts[2] == 0 and counts[1] + counts[3] == 500


@pytest.mark.parametrize("name", ALL)
def test_same_seed_same_choices(name):
    a, b = make_strategy(name, 3, 3), make_strategy(name, 3, 3)
    ra, rb = np.random.default_rng(7), np.random.default_rng(7)
    for t in range(50):
        values = np.array([t % 3, 1.0, 0.5])
        x, y = a.select(t % 3, values, ra), b.select(t % 3, values, rb)
        assert x == y
        a.observe(t % 3, x, 0.3, 0.03)
        b.observe(t % 3, y, 0.3, 0.03)


def test_epsilon_greedy_extremes():
    assert draws(EpsilonGreedy(1, 3, epsilon=0.0), [0.0, 2.0, 1.0], n=200).tolist() == [0, 200, 0]
    counts = draws(EpsilonGreedy(1, 3, epsilon=1.0), [0.0, 2.0, 1.0], n=3000)
    assert counts.min() > 900


def test_epsilon_decreasing_schedule():
    s = EpsilonDecreasing(1, 2, epsilon=0.8, decay=0.5, min_epsilon=0.1)
    seen = []
    for _ in range(4):
        seen.append(s.epsilon(0))
        s.observe(0, 0, 0.0, 0.0)
    assert seen == pytest.approx([0.8, 0.4, 0.2, 0.1])
    s.observe(0, 0, 0.0, 0.0)
    assert s.epsilon(0) == 0.1  # the floor


def test_softmax_frequencies_follow_boltzmann():
    q, t = np.array([1.0, 0.0, -1.0]), 0.5
    p = np.exp(q / t) / np.exp(q / t).sum()
    counts = draws(Softmax(1, 3, temperature=t), q, n=20000)
    np.testing.assert_allclose(counts / 20000, p, atol=0.015)


def test_softmax_is_stable_for_large_values():
    counts = draws(Softmax(1, 2, temperature=0.01), [1000.0, 999.0], n=100)
    assert counts.tolist() == [100, 0]


def test_annealing_paper_schedule_goes_negative():
    s = SoftmaxAnnealing(1, 2, t_max=0.1, t_min=0.01, eta=0.9, variant="paper")
    temps = [float(s.temperature)]
    for _ in range(3):
        s.observe(0, 0, 0.0, 0.0)
        temps.append(float(s.temperature))
    assert temps == pytest.approx([0.1, 0.01, -0.071, -0.1439])
    # a negative temperature prefers the worst action
    assert draws(s, [1.0, 0.0], n=200).tolist() == [0, 200]


def test_annealing_repaired_schedule_decays_to_t_min():
    s = SoftmaxAnnealing(1, 2, t_max=0.1, t_min=0.01, eta=0.9)
    temps = []
    for _ in range(200):
        s.observe(0, 0, 0.0, 0.0)
        temps.append(float(s.temperature))
    assert temps[:2] == pytest.approx([0.091, 0.0829])
    assert all(a > b for a, b in itertools.pairwise(temps) if a - 0.01 > 1e-12)
    assert temps[-1] == pytest.approx(0.01)


def test_normalized_entropy_hand_values():
    assert normalized_entropy([1, 1]) == pytest.approx(1.0)
    assert normalized_entropy([3, 0]) == 0.0
    assert normalized_entropy([2, 1]) == pytest.approx(
        -(2 / 3 * math.log(2 / 3) + 1 / 3 * math.log(1 / 3)) / math.log(2)
    )
    assert normalized_entropy([0, 0, 0]) == 0.0
    assert normalized_entropy([5]) == 1.0


def _reference_ae_epsilons(n_actions: int, steps: list[tuple[int, int, float]], **params: object) -> list[float]:
    """AE's epsilon after each step, computed with normalized_entropy on numpy arrays (the reference)."""
    counts = np.zeros((3, n_actions), dtype=np.int64)
    out = []
    for state, action, td_error in steps:
        counts[state, action] += 1
        explore = 1.0 - normalized_entropy(counts[state])
        x = abs(td_error) / max(1, int(counts[state].sum()))
        if params.get("variant", "repaired") == "repaired" and x >= 0.02:
            out.append(explore)
        else:
            out.append(explore * (1.0 - math.exp(-x)))
    return out


def _entropy_by_hand(counts: list[int]) -> float:
    """Eq 19-20 written out: math.log, added from the first action to the last."""
    total, acc = sum(counts), 0.0
    for c in counts:
        if c > 0:
            acc += c / total * math.log(c / total)
    return -acc / math.log(len(counts))


@settings(max_examples=200, deadline=None)
@given(counts=st.lists(st.integers(0, 10**7), min_size=2, max_size=12).filter(lambda c: sum(c) > 0))
def test_normalized_entropy_is_eq_19_20_with_the_c_librarys_log_bit_for_bit(counts):
    assert normalized_entropy(np.array(counts)).hex() == _entropy_by_hand(counts).hex()
    p = np.array([c for c in counts if c]) / sum(counts)
    assert normalized_entropy(counts) == pytest.approx(-(p * np.log(p)).sum() / math.log(len(counts)), abs=1e-12)


def test_ae_does_not_use_numpys_log_whose_last_bit_depends_on_the_cpu(monkeypatch):
    def refuse(*args, **kwargs):
        raise AssertionError("np.log called")

    monkeypatch.setattr(np, "log", refuse)
    ae = AdaptiveExploration(2, 4)
    for action in (0, 1, 1, 3):
        ae.observe(0, action, 0.5, 0.05)
    assert ae.epsilon(0) == 1.0 - _entropy_by_hand([1, 2, 0, 1])
    assert normalized_entropy([1, 2, 0, 1]) == _entropy_by_hand([1, 2, 0, 1])


@settings(max_examples=60, deadline=None)
@given(
    n_actions=st.sampled_from([1, 2, 4, 9]),
    variant=st.sampled_from(["repaired", "paper"]),
    data=st.data(),
)
def test_ae_epsilons_follow_eq_18_21_on_any_action_count(n_actions, variant, data):
    steps = data.draw(
        st.lists(
            st.tuples(st.integers(0, 2), st.integers(0, n_actions - 1), st.floats(-50, 50, allow_nan=False)),
            min_size=1,
            max_size=60,
        )
    )
    ae = AdaptiveExploration(3, n_actions, variant=variant)
    got = []
    for state, action, td_error in steps:
        ae.observe(state, action, td_error, 0.1 * td_error)
        got.append(ae.epsilon(state))
    expected = _reference_ae_epsilons(n_actions, steps, variant=variant)  # one action: entropy 1, epsilon 0
    assert [e.hex() for e in got] == [e.hex() for e in expected]


def test_ae_repaired_branches():
    ae = AdaptiveExploration(2, 2, h_c=0.02)
    assert ae.epsilon(0) == 1.0  # unvisited
    ae.observe(0, 0, td_error=10.0, q_change=3.0)  # counts [1, 0]: Hbar 0; x = 10 >= h_c -> 1 - Hbar
    assert ae.epsilon(0) == 1.0
    ae.observe(0, 1, td_error=0.01, q_change=0.0)  # counts [1, 1]: Hbar 1 -> 0
    assert ae.epsilon(0) == 0.0
    ae.observe(0, 0, td_error=0.03, q_change=0.0)  # counts [2, 1]: x = 0.01 < h_c
    explore = 1 - normalized_entropy([2, 1])
    assert ae.epsilon(0) == pytest.approx(explore * (1 - math.exp(-0.01)))
    ae.observe(0, 0, td_error=0.3, q_change=0.0)  # counts [3, 1]: x = 0.075 >= h_c
    assert ae.epsilon(0) == pytest.approx(1 - normalized_entropy([3, 1]))
    assert ae.epsilon(1) == 1.0


def test_ae_paper_variant_never_takes_the_first_branch():
    ae = AdaptiveExploration(1, 2, h_c=0.02, variant="paper")
    ae.observe(0, 0, td_error=10.0, q_change=3.0)  # x_paper = -10 < h_c
    assert ae.epsilon(0) == pytest.approx(1.0 * (1 - math.exp(-10.0)))


def test_vdbe_hand_update():
    v = VDBE(1, 2, sigma=1.0)
    v.observe(0, 0, td_error=10.0, q_change=1.0)
    f = (1 - math.exp(-1)) / (1 + math.exp(-1))
    assert v.epsilon(0) == pytest.approx(0.5 * f + 0.5 * 1.0)


def test_ucb_tries_untried_actions_first_then_uses_the_bonus():
    u = UCB1(1, 2, c=1.0)
    rng = np.random.default_rng(0)
    first = u.select(0, np.array([0.0, 9.0]), rng)
    u.observe(0, first, 0.0, 0.0)
    second = u.select(0, np.array([0.0, 9.0]), rng)
    assert {first, second} == {0, 1}
    u.counts[0] = [1, 3]  # N(s) = 4: bonuses sqrt(2 ln 4 / 1) = 1.665 and sqrt(2 ln 4 / 3) = 0.961
    assert u.select(0, np.array([0.0, 0.5]), rng) == 0
    assert u.select(0, np.array([0.0, 0.8]), rng) == 1


@pytest.mark.parametrize(
    ("name", "params", "message"),
    [
        ("epsilon-greedy", {"epsilon": 1.5}, r"epsilon must lie in \[0.0, 1.0\]"),
        ("epsilon-greedy", {"epsilon": float("nan")}, "epsilon must be finite"),
        ("epsilon-decreasing", {"decay": 0.0}, r"decay must lie in \(0.0, 1.0\]"),
        ("epsilon-decreasing", {"epsilon": 0.1, "min_epsilon": 0.5}, "min_epsilon"),
        ("softmax", {"temperature": 0.0}, "temperature must be > 0"),
        ("softmax", {"temperature": -1.0}, "temperature must be > 0"),
        ("softmax-sa", {"t_min": 0.5, "t_max": 0.1}, "t_min"),
        ("softmax-sa", {"eta": 1.2}, r"eta must lie in \[0.0, 1.0\]"),
        ("softmax-sa", {"variant": "other"}, "variant must be one of"),
        ("ae", {"h_c": 0.0}, "h_c must be > 0"),
        ("vdbe", {"sigma": -1.0}, "sigma must be > 0"),
        ("ucb", {"c": -0.1}, "c must lie in"),
        ("nope", {}, "strategy must be one of"),
    ],
)
def test_bad_parameters_are_rejected(name, params, message):
    with pytest.raises(ValueError, match=message):
        make_strategy(name, 2, 2, **params)


def test_unknown_parameter_names_the_strategy():
    with pytest.raises(TypeError, match=r"strategy 'softmax'.*epsilon"):
        make_strategy("softmax", 2, 2, epsilon=0.1)


@pytest.mark.parametrize(
    ("mask", "error", "message"),
    [
        ([0, 0], ValueError, "allows no action"),
        ([1, 1, 1], ValueError, r"shape \(2,\)"),
        ([0.5, 1.0], TypeError, "bool or int8"),
        ([2, 1], ValueError, "0 or 1"),
    ],
)
def test_bad_masks_are_rejected(mask, error, message):
    with pytest.raises(error, match=message):
        EpsilonGreedy(1, 2).select(0, np.zeros(2), np.random.default_rng(0), np.array(mask))


def test_state_dict_round_trip_and_shape_check():
    a = AdaptiveExploration(3, 2)
    a.observe(1, 0, 1.0, 0.1)
    b = AdaptiveExploration(3, 2)
    b.load_state_dict(a.state_dict())
    np.testing.assert_array_equal(b.counts, a.counts)
    with pytest.raises(ValueError, match="must have shape"):
        AdaptiveExploration(4, 2).load_state_dict(a.state_dict())


@settings(max_examples=60, deadline=None)
@given(
    st.sampled_from(ALL),
    st.lists(st.floats(-1e3, 1e3), min_size=1, max_size=6).flatmap(
        lambda v: st.tuples(st.just(v), st.lists(st.booleans(), min_size=len(v), max_size=len(v)).filter(any))
    ),
    st.integers(0, 2**16),
)
def test_any_strategy_picks_an_allowed_action_for_any_values_and_mask(name, values_and_mask, seed):
    values, mask = values_and_mask
    strategy = make_strategy(name, 2, len(values))
    rng = np.random.default_rng(seed)
    for t in range(5):
        action = strategy.select(t % 2, np.array(values), rng, np.array(mask))
        assert 0 <= action < len(values) and mask[action]
        strategy.observe(t % 2, action, td_error=float(values[action]), q_change=0.1 * float(values[action]))


@given(
    st.lists(st.floats(-1e300, 1e300), min_size=2, max_size=6),
    st.sampled_from([1e-300, 1e-100, 1e-12]),
    st.integers(0, 2**32 - 1),
)
def test_softmax_at_a_tiny_temperature_is_greedy_among_the_best(values, temperature, seed):
    from aemadm_arena.exploration import boltzmann_action

    v = np.array(values)
    pick = boltzmann_action(v, temperature, np.random.default_rng(seed), None)
    gaps = v.max() - v
    assert gaps[pick] <= temperature * 50  # weight exp(-gap / T) of anything further is below 1e-21


def test_a_mask_of_the_wrong_length_or_type_is_refused_on_every_path():
    from gymnasium import spaces

    import aemadm_arena.agents as agents

    agent = agents.make("epsilon-greedy", spaces.Discrete(3), spaces.Discrete(2), seed=0, rule="sarsa")
    agent.learn(0, 0, 0.0, 1, False)  # a pending SARSA action for state 1
    with pytest.raises(ValueError, match=r"action_mask must have shape \(2,\)"):
        agent.act(1, action_mask=[1, 1, 1])
    with pytest.raises(TypeError, match="action_mask must be bool or int8"):
        agent.act(1, action_mask=np.array([0.5, 1.0]))
