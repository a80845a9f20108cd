"""Which `tracker` a frozen deep policy meets: the one it trained against before d898213, or the one that scores it.

Until d898213, `train` gave a scripted opponent the learner's observation and action types, so a
vector-observing policy trained against a tracker that saw exact vectors (and, against full actions, aimed and
fired with its own gunner). Tournaments, `reproduce baselines` and the evaluation suite field the tracker with
the arena's defaults, the paper's bins and moves (the shared gunner fires for it). This plays each policy
trained before the fix (the reference table's first deep policies, kept in
``docs/results/evaluation/policies-30k/``, and the aim-features MaskablePPO), frozen, 20 rounds 1 v 1 against
both (rounds of at most 1000 steps, one seed) and prints the score ratio per robot (0.5 is an even fight):

    python studies/opponent_types_probe.py > docs/results/deep-fixes/opponent_types_probe.txt
"""

from __future__ import annotations

from pathlib import Path

from aemadm_arena.experiments._arena import ArenaConfig
from aemadm_arena.experiments.baselines import BaselinesConfig, _score_ratio
from aemadm_arena.tournament.entrants import Entrant, parse_spec

DOCS = Path(__file__).parents[1] / "docs"
POLICIES = {  # label -> (checkpoint, the action type it plays with)
    "PPO (reference table, 30,000 steps)": ("results/evaluation/policies-30k/ppo.npz", "paper"),
    "DQN (reference table, 30,000 steps)": ("results/evaluation/policies-30k/dqn.npz", "paper"),
    "MaskablePPO, aim features (90,000 steps)": ("results/deep-fixes/maskable-ppo-aim.npz", "full"),
}
ROUNDS, SEED, MAX_CYCLES = 20, 7, 1000
SCORING = BaselinesConfig(eval_rounds=ROUNDS)  # scored as reproduce baselines scores against tracker


def ratio(policy: Entrant, arena: ArenaConfig) -> float:
    return _score_ratio(policy, arena, SCORING, SEED)


def main() -> None:
    print(f"score ratio per robot against tracker, {ROUNDS} rounds 1 v 1, seed {SEED}")
    print("policy | tracker as trained against before d898213 | tracker that scores it (the arena's defaults)")
    for label, (path, action_type) in POLICIES.items():
        policy = parse_spec(f"{DOCS / path}:learn=false")
        trained_against = ArenaConfig(max_cycles=MAX_CYCLES, obs_type="vector", action_type=action_type)
        scored_by = ArenaConfig(max_cycles=MAX_CYCLES)
        print(f"{label} | {ratio(policy, trained_against):.3f} | {ratio(policy, scored_by):.3f}")


if __name__ == "__main__":
    main()
