"""Tabular TD learners: one Q-table with any exploration strategy, and the MADM / AE-MADM agents."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from gymnasium import spaces
from numpy.typing import ArrayLike, NDArray

from aemadm_arena import madm
from aemadm_arena._validate import action_mask as check_mask
from aemadm_arena._validate import as_float_array, integer, real, restored
from aemadm_arena.agents import _madm_fast
from aemadm_arena.agents.base import TabularBase
from aemadm_arena.agents.params import MADMParams, OneTableParams, RewardSignal, Rule, learner_params, strategy_values
from aemadm_arena.declared import Declared
from aemadm_arena.declared import names as checked_names
from aemadm_arena.errors import ArgumentTypeError, ArgumentValueError
from aemadm_arena.exploration import Exploration, make_strategy
from aemadm_arena.rewards import RunningScale, RunningStandardizer, source_reward_paper

__all__ = ["MADMAgent", "TabularAgent"]

Transition = tuple[int, int, int, bool]  # (state, action, next_state, terminated) as row indices


class _TDLearner(TabularBase):
    """A source Q-table updated by Q-learning or SARSA (Algorithm 1), actions chosen by a strategy.

    Its parameters are one declared instance (:func:`~aemadm_arena.agents.params.learner_params`), checked
    where it was made; ``params=None`` is every default, and a mapping is parsed by the declaration.
    """

    Decision: type[Declared]  # the declaration part beyond TD's and the strategy's

    def __init__(self, name: str, observation_space: spaces.Space[Any], action_space: spaces.Space[Any],
                 strategy: str, *, seed: int | None = None, params: Declared | Mapping[str, Any] | None = None,
                 ) -> None:  # fmt: skip
        """``strategy``: the exploration strategy's name (:data:`aemadm_arena.exploration.STRATEGIES`)."""
        self.strategy_name = strategy
        super().__init__(name, observation_space, action_space, seed=seed, params=params)

    def _declaration(self) -> type[Declared]:
        return learner_params(self.strategy_name, self.Decision)

    def _start(self) -> None:
        settings, strategy = self.settings, self.strategy_name
        self.alpha: float = settings.alpha
        self.gamma: float = settings.gamma
        self.rule: Rule = settings.rule
        self.init_q: float = settings.init_q
        self.q = np.full((self.n_states, self.n_actions), self.init_q)
        given = strategy_values(settings, strategy, self.Decision)
        self.strategy: Exploration = make_strategy(strategy, self.n_states, self.n_actions, **given)
        self._pending: tuple[int, int] | None = None  # SARSA: (s', a') chosen while learning, taken by act
        self.subtasks: tuple[str, ...] = ()
        self.standardizer: RunningScale | RunningStandardizer | None = None

    def _values(self, state: int) -> NDArray[np.float64]:
        """The values the strategy is greedy on in ``state``."""
        return self.q[state]

    def _choose(self, state: int, action_mask: ArrayLike | None) -> int:
        return self.strategy.select(state, self._values(state), self.rng, action_mask)

    def batch(self, num_envs: int) -> Any:
        """This learner as it is now, frozen, for ``num_envs`` arenas: one compiled call acts for all of them,
        arena ``i`` as this agent reseeded with the seed its ``reset`` gives
        (:class:`~aemadm_arena.agents._tabular_batched.BatchedTabular`); None for a strategy from outside the
        package or an action mask (full actions), which act arena by arena."""
        from aemadm_arena.agents._tabular_batched import BatchedTabular, batchable

        return BatchedTabular(self, integer(num_envs, "num_envs", minimum=1)) if batchable(self) else None

    def act(self, observation: Any, action_mask: ArrayLike | None = None) -> int:
        """An action for ``observation`` (honouring ``action_mask``: 1 = allowed)."""
        state = self._state(observation)
        mask = check_mask(self._mask_of(observation, action_mask), self.n_actions)  # checked on every path
        pending, self._pending = self._pending, None
        if pending is not None and pending[0] == state and (mask is None or bool(mask[pending[1]])):
            return self._to_action(pending[1])
        return self._to_action(self._choose(state, mask))

    def _next_mask(self, next_observation: Any, info: Mapping[str, Any] | None) -> NDArray[np.bool_] | None:
        """The actions allowed in the next state: the masked observation's, else ``info["action_mask"]``.

        An env's step info describes the state it returns, so its ``action_mask`` is the next state's.
        """
        mask = self._mask_of(next_observation, None)
        if mask is None and info is not None:
            mask = info.get("action_mask")
        return check_mask(mask, self.n_actions, "the next action_mask", allow_empty=True)

    def _td_update(
        self,
        q: NDArray[np.float64],
        s: int,
        a: int,
        reward: float,
        s_next: int,
        terminated: bool,
        next_mask: NDArray[np.bool_] | None,
    ) -> float:
        """Apply one TD update to table ``q`` in place; returns the TD error.

        The bootstrap only looks at actions allowed in ``s_next``: Q-learning maxes over them; SARSA draws its
        next action under the next mask, and ``act`` then returns exactly that action. (A next state that
        allows no action arrives here as ``terminated``: see :meth:`learn`.)
        """
        if terminated:
            target = reward
        elif self.rule == "sarsa":
            if self._pending is None:
                self._pending = (s_next, self._choose(s_next, next_mask))
            target = reward + self.gamma * q[s_next, self._pending[1]]
        else:
            target = reward + self.gamma * _allowed_max(q[s_next], next_mask)
        td_error = float(target - q[s, a])
        q[s, a] += self.alpha * td_error
        return td_error

    def learn(
        self,
        observation: Any,
        action: Any,
        reward: float,
        next_observation: Any,
        terminated: bool,
        info: Mapping[str, Any] | None = None,
    ) -> None:
        """One TD step on the transition; with SARSA the next action is chosen here and reused by ``act``."""
        s, a = self._state(observation), self._action(action)
        s_next = self._state(next_observation, "next_observation")
        reward, terminated = self._transition(reward, terminated)
        next_mask = self._next_mask(next_observation, info)
        if next_mask is not None and not next_mask.any():
            terminated = True  # nothing can be done next: bootstrap 0, as for a terminal state
        self._pending = None
        td_error = self._learn_step(reward, info, (s, a, s_next, terminated), next_mask)
        self.strategy.observe(s, a, td_error, self.alpha * td_error)

    def _learn_step(
        self, reward: float, info: Mapping[str, Any] | None, transition: Transition, next_mask: NDArray[np.bool_] | None
    ) -> float:
        """The table updates of one checked transition (the env's reward, for a single-table learner);
        returns the source table's TD error."""
        s, a, s_next, terminated = transition
        return self._td_update(self.q, s, a, reward, s_next, terminated, next_mask)

    def _components(self, info: Mapping[str, Any] | None) -> NDArray[np.float64] | None:
        """``info["reward_components"]`` as an array in :attr:`subtasks` order (``None`` if absent and no
        sub-tasks are known); the first mapping seen names the sub-tasks."""
        components = None if info is None else info.get("reward_components")
        if components is None:
            if self.subtasks:
                raise ArgumentValueError(f"info['reward_components'] with keys {list(self.subtasks)} is required")
            return None
        if type(components) is not dict and not isinstance(components, Mapping):  # a dict skips the ABC check
            raise ArgumentTypeError(f"info['reward_components'] must be a mapping; got {type(components).__name__}")
        if not self.subtasks:
            self._set_subtasks(list(components))
        try:
            values = [components[k] for k in self.subtasks]
        except KeyError:
            values = []
        if len(components) != len(self.subtasks) or len(values) != len(self.subtasks):
            raise ArgumentValueError(
                f"info['reward_components'] must have keys {list(self.subtasks)}; got {list(components)}"
            )
        for v in values:
            if type(v) is not float or v - v != 0.0:  # not a finite float: check each, with a clear message
                values = [real(components[k], f"reward_components[{k!r}]") for k in self.subtasks]
                break
        return np.array(values)

    def _set_subtasks(self, names: Sequence[str]) -> None:
        """Name the sub-tasks; their rewards are standardized over time (MADM overrides: its tables too)."""
        self.subtasks = checked_names(names, "subtasks")
        self.standardizer = RunningStandardizer(len(self.subtasks))

    def mean_epsilon(self, *, reset: bool = True) -> float | None:
        """The mean probability of a random action over the ``act`` calls since the last reset.

        ``None`` for strategies without an epsilon (softmax, UCB) or before any call. Reproductions call it
        at the end of every episode to plot how much an agent explored.
        """
        return self.strategy.mean_epsilon(reset=reset)

    def _params(self) -> dict[str, Any]:
        """The checkpoint's parameters: the declared instance's record, the sub-tasks as learned so far."""
        return {**self.settings.record(), "subtasks": list(self.subtasks) or None}

    def _arrays(self) -> dict[str, NDArray[Any]]:
        pending = np.array(self._pending if self._pending is not None else (-1, -1), dtype=np.int64)
        return {"q": self.q, "pending": pending, **_prefixed("strategy__", self.strategy.state_dict())}

    def _restore(self, arrays: dict[str, NDArray[Any]]) -> None:
        self.q = restored(arrays, "q", self.q, self.name)
        s_next, a_next = (int(x) for x in restored(arrays, "pending", np.zeros(2, np.int64), self.name))
        if (s_next, a_next) == (-1, -1):
            self._pending = None
        elif 0 <= s_next < self.n_states and 0 <= a_next < self.n_actions:
            self._pending = (s_next, a_next)
        else:
            raise ArgumentValueError(
                f"{self.name} state 'pending' must be (-1, -1) or a (state, action); got {s_next, a_next}"
            )
        self.strategy.load_state_dict(_unprefixed("strategy__", arrays))

    def _standardizer_arrays(self) -> dict[str, NDArray[Any]]:
        """The running standardizer's state as checkpoint arrays (none without sub-tasks)."""
        return {} if self.standardizer is None else _prefixed("standardizer__", self.standardizer.state_dict())

    def _restore_standardizer(self, arrays: dict[str, NDArray[Any]]) -> None:
        if self.standardizer is not None:
            self.standardizer.load_state_dict(_unprefixed("standardizer__", arrays))


def _prefixed(prefix: str, state: Mapping[str, NDArray[Any]]) -> dict[str, NDArray[Any]]:
    """A component's state as checkpoint arrays named ``prefix + key``."""
    return {f"{prefix}{k}": v for k, v in state.items()}


def _unprefixed(prefix: str, arrays: Mapping[str, NDArray[Any]]) -> dict[str, NDArray[Any]]:
    """The arrays named ``prefix + key``, by ``key``: what :func:`_prefixed` wrote."""
    return {k[len(prefix) :]: v for k, v in arrays.items() if k.startswith(prefix)}


def _allowed_max(values: NDArray[np.float64], mask: NDArray[np.bool_] | None) -> float:
    return float(values.max() if mask is None else values[mask].max())


class TabularAgent(_TDLearner):
    """A single Q-table with one exploration strategy: ``epsilon-greedy``, ``ae``, ``softmax``, ... .

    The observation space is ``Discrete``, or PettingZoo's ``Dict(observation=Discrete, action_mask=...)``,
    whose mask ``act`` then honours unless an explicit ``action_mask`` is given.

    Parameters (declared in :mod:`aemadm_arena.agents.params`): ``alpha`` (learning rate, (0, 1]),
    ``gamma`` (discount, [0, 1]), ``rule`` (``"q-learning"`` or ``"sarsa"``), ``init_q`` (initial Q-value),
    ``reward`` (what the table learns from: ``"env"``, the env's reward, by default; or ``"subtasks"``, the
    sub-task rewards of ``info["reward_components"]`` standardized over time and averaged, exactly the signal
    :class:`MADMAgent`'s source table learns from, so that a single-table learner and MADM can be compared
    on the same reward), ``subtasks`` (their names with ``reward="subtasks"``; ``None`` takes them from the
    first ``reward_components`` seen); the rest go to the strategy (see :mod:`aemadm_arena.exploration`).
    """

    Decision = OneTableParams

    def _start(self) -> None:
        super()._start()
        settings = self.settings
        self.reward: RewardSignal = settings.reward
        if settings.subtasks is not None:
            self._set_subtasks(settings.subtasks)

    def _learn_step(
        self, reward: float, info: Mapping[str, Any] | None, transition: Transition, next_mask: NDArray[np.bool_] | None
    ) -> float:
        if self.reward == "subtasks":
            components = self._components(info)
            if components is None:
                raise ArgumentValueError("reward='subtasks' learns from info['reward_components']; the env gave none")
            assert self.standardizer is not None
            reward = self.standardizer(components)
        return super()._learn_step(reward, info, transition, next_mask)

    def _params(self) -> dict[str, Any]:
        params = super()._params()
        if self.reward == "env":  # the checkpoint of a learner on the env's reward is as before
            del params["reward"], params["subtasks"]
        return params

    def _arrays(self) -> dict[str, NDArray[Any]]:
        return {**super()._arrays(), **self._standardizer_arrays()}

    def _restore(self, arrays: dict[str, NDArray[Any]]) -> None:
        super()._restore(arrays)
        self._restore_standardizer(arrays)


class MADMAgent(_TDLearner):
    """MADM and AE-MADM (Algorithm 2): act greedily on VOWA scores of the sub-task and source Q-tables.

    The decision matrix of a state stacks the m sub-task Q-rows and the source Q-row (Eq 22); every action
    is scored by VOWA over its column (Eq 23-26, :func:`aemadm_arena.madm.vowa_scores`), and the strategy
    explores around the argmax (``epsilon-greedy`` for ``madm``, the adaptive ``ae`` for ``ae-madm``).

    Learning from ``info["reward_components"]`` (a mapping sub-task name -> reward): each sub-task table
    takes a Q-learning step on its own reward (Algorithm 1) when ``learn_subtasks`` is true; the source
    table learns from the sub-task rewards normalised over time and averaged: ``standardization="running"``
    (default, chosen on the WMR evidence: running z-score, :class:`~aemadm_arena.rewards.RunningStandardizer`),
    ``"scale"`` (each divided by its largest ``|r|`` so far, :class:`~aemadm_arena.rewards.RunningScale`:
    sign-preserving, keeps the task) or ``"paper"`` (Eq 14-17 as printed, identically 0); ``docs/ERRATA.md``
    item 1 compares them. Without sub-tasks the
    source table learns from the env's reward, and the agent reduces to its strategy on one table.

    Parameters beyond :class:`TabularAgent`'s: ``subtasks`` (names; ``None`` takes them from the first
    ``reward_components`` seen), ``subtask_tables`` (pre-trained ``(n_states, n_actions)`` tables by
    name), ``learn_subtasks``, ``standardization``, ``warmup`` and ``sigma_floor`` (of the running
    z-score), ``variant``, ``power`` (the support's exponent n) and ``normalize`` (of VOWA).
    """

    Decision = MADMParams

    def _start(self) -> None:
        super()._start()
        settings = self.settings
        self.learn_subtasks: bool = settings.learn_subtasks
        self.standardization: str = settings.standardization
        self.warmup: int = settings.warmup
        self.sigma_floor: float = settings.sigma_floor
        self.variant: madm.Variant = settings.variant
        self.power: int = settings.power
        self.normalize: madm.Normalize = settings.normalize
        subtasks, subtask_tables = settings.subtasks, settings.subtask_tables
        self.use_fast_path = True  # False: always the numpy reference path (the fast one is tested against it)
        self._fast_for: tuple[str, ...] | None = None
        self._fast_ok = False
        self._scores_out = np.empty(self.n_actions)
        self.subtask_q = np.zeros((0, self.n_states, self.n_actions))
        names = list(subtasks) if subtasks is not None else (list(subtask_tables) if subtask_tables else None)
        if names is not None:
            self._set_subtasks(names)
        for key, table in (subtask_tables or {}).items():
            self.set_subtask_table(key, table)

    def _set_subtasks(self, names: Sequence[str]) -> None:
        self.subtasks = checked_names(names, "subtasks")
        self.subtask_q = np.full((len(names), self.n_states, self.n_actions), self.init_q)
        if self.standardization == "running":
            self.standardizer = RunningStandardizer(len(names), warmup=self.warmup, sigma_floor=self.sigma_floor)
        else:
            self.standardizer = RunningScale(len(names))

    def set_subtask_table(self, subtask: str, table: ArrayLike) -> None:
        """Install a pre-trained Q-table (``(n_states, n_actions)``) for ``subtask``."""
        if subtask not in self.subtasks:
            raise ArgumentValueError(f"subtask must be one of {list(self.subtasks)}; got {subtask!r}")
        values = as_float_array(table, f"subtask_tables[{subtask!r}]", ndim=2)
        if values.shape != (self.n_states, self.n_actions):
            raise ArgumentValueError(
                f"subtask_tables[{subtask!r}] must have shape {(self.n_states, self.n_actions)}; got {values.shape}"
            )
        self.subtask_q[self.subtasks.index(subtask)] = values

    def decision_matrix(self, observation: Any) -> NDArray[np.float64]:
        """The ``(m + 1, n_actions)`` matrix of Eq 22 for ``observation``: sub-task rows, then the source row."""
        return self._matrix(self._state(observation))

    def _matrix(self, state: int) -> NDArray[np.float64]:
        return np.concatenate([self.subtask_q[:, state, :], self.q[None, state, :]])

    def _fast(self) -> bool:
        """Whether the compiled kernels (:mod:`aemadm_arena.agents._madm_fast`) compute this agent's steps."""
        if self._fast_for != self.subtasks:  # decided once per set of sub-tasks
            self._fast_for = self.subtasks
            self._fast_ok = _madm_fast.scores(
                variant=self.variant, power=self.power, n_attributes=len(self.subtasks) + 1
            )
        return self.use_fast_path and self._fast_ok

    def _values(self, state: int) -> NDArray[np.float64]:
        if self._fast():  # into one buffer: every caller hands the scores to a strategy that reads them at once
            minmax = self.normalize == "minmax"
            scores = _madm_fast.state_scores(self.subtask_q, self.q, state, self.power, minmax, self._scores_out)
            if scores is not None:
                return scores
        return madm._scores(self._matrix(state), self.variant, self.power, self.normalize)

    def all_scores(self) -> NDArray[np.float64]:
        """VOWA scores of every action in every state, ``(n_states, n_actions)``, in one batched call."""
        stacked = np.concatenate([self.subtask_q, self.q[None]], axis=0).transpose(1, 0, 2)
        return madm._scores(stacked, self.variant, self.power, self.normalize)

    def _learn_step(
        self, reward: float, info: Mapping[str, Any] | None, transition: Transition, next_mask: NDArray[np.bool_] | None
    ) -> float:
        """Algorithm 2's updates: every sub-task table on its reward, the source table on the standardized
        sub-task rewards (see the class docstring); the compiled kernel where it applies, else the reference."""
        rewards = self._components(info)
        fast = self._fast() and _madm_fast.learns(rule=self.rule, standardization=self.standardization)
        if rewards is None or not fast:
            s, a, s_next, terminated = transition
            source_reward = reward if rewards is None else self._subtask_reward(rewards, transition, next_mask)
            return self._td_update(self.q, s, a, source_reward, s_next, terminated, next_mask)
        assert self.standardizer is not None
        return _madm_fast.learn_step(
            self.subtask_q,
            self.q,
            transition,
            next_mask,
            rewards,
            self.alpha,
            self.gamma,
            self.learn_subtasks,
            self.standardizer,
            self.standardization == "running",
        )

    def _subtask_reward(
        self, rewards: NDArray[np.float64], transition: Transition, next_mask: NDArray[np.bool_] | None
    ) -> float:
        """The reference path: the sub-task tables learn (if they do), then the source reward of ``rewards``."""
        if self.learn_subtasks:
            self._learn_subtasks(rewards, transition, next_mask)
        if self.standardization == "paper":
            return float(source_reward_paper(rewards))
        assert self.standardizer is not None
        return self.standardizer(rewards)

    def _learn_subtasks(
        self, rewards: NDArray[np.float64], transition: Transition, next_mask: NDArray[np.bool_] | None
    ) -> None:
        """Algorithm 1's Q-learning step for every sub-task table, maxing over the next state's allowed actions."""
        s, a, s_next, terminated = transition
        q = self.subtask_q
        if terminated:
            bootstrap: Any = 0.0
        else:
            nxt = q[:, s_next, :] if next_mask is None else q[:, s_next, next_mask]
            bootstrap = self.gamma * nxt.max(axis=1)
        q[:, s, a] += self.alpha * (rewards + bootstrap - q[:, s, a])

    def _arrays(self) -> dict[str, NDArray[Any]]:
        return {**super()._arrays(), "subtask_q": self.subtask_q, **self._standardizer_arrays()}

    def _restore(self, arrays: dict[str, NDArray[Any]]) -> None:
        super()._restore(arrays)
        self.subtask_q = restored(arrays, "subtask_q", self.subtask_q, self.name)
        self._restore_standardizer(arrays)
