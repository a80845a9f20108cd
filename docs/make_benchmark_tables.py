"""Rewrite the benchmark tables of docs/benchmarks.md, and the README's timings, from docs/benchmarks/*.json
(made by benchmarks/*.py).

    python docs/make_benchmark_tables.py

Each table sits between ``<!-- NAME -->`` and ``<!-- /NAME -->`` markers; nothing else is touched.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

DOCS = Path(__file__).parent


def core(b: dict) -> str:
    v = b["vowa"]
    rows = [
        (
            "AE-MADM decision, 4 actions, 3 sub-task tables, batched over all 320 states (amortized)",
            f"{v['ae_madm_decision_batched_amortized_us']:.1f} us",
            "< 20 us",
        ),
        (
            "AE-MADM decision, the same, one state (`agent.act`)",
            f"{v['ae_madm_decision_unbatched_us']:.1f} us",
            "< 100 us",
        ),
        ("`vowa_scores` of one (4 x 4) decision matrix", f"{v['vowa_scores_single_state_per_s']:,.0f} /s", ""),
        ("`vowa_scores` batched, states", f"{v['vowa_scores_batched_states_per_s']:,.0f} /s", ""),
        (
            "Migration-v0 env steps (raw env, 10 layers)",
            f"{b['migration_env_steps_per_s']['raw_layers_10']:,.0f} /s",
            "",
        ),
        (
            "Migration-v0 env steps (through `gym.make`, 10 layers)",
            f"{b['migration_env_steps_per_s']['gym_make_layers_10']:,.0f} /s",
            "",
        ),
    ]
    lines = ["| measure | value | goal |", "|---|---|---|", *(f"| {a} | {x} | {g} |" for a, x, g in rows), ""]
    lines += ["`act` + `learn` per second, 320 states x 4 actions (MADM agents with 3 sub-task tables):", ""]
    lines += [
        "| agent | steps/s |",
        "|---|---|",
        *(f"| {k} | {x:,.0f} |" for k, x in b["act_learn_steps_per_s"].items()),
    ]
    return "\n".join(lines)


def tank(d: dict) -> str:
    p, m = d["pistonball_v6"], d["memory"]
    lines = ["| env | env steps/s | agent-steps/s |", "|---|---|---|"]
    lines.append(f"| pistonball_v6 (anchor) | {p['env_steps_per_s']:,.0f} | {p['agent_steps_per_s']:,.0f} |")
    lines += [
        f"| {k} | {x['env_steps_per_s']:,.0f} | {x['agent_steps_per_s']:,.0f} |"
        for k, x in sorted(d["tank_arena"].items())
    ]
    one, goals = d["tank_arena"]["1v1/paper/paper"]["agent_steps_per_s"], d["goals"]
    speed_met = goals["at_least_10x_pistonball"] and goals["1v1_paper_at_least_20000_agent_steps_per_s"]
    lines += [
        "",
        f"- 1v1 paper mode: {one:,.0f} agent-steps/s, {d['ratio_1v1_paper_to_pistonball']:.1f}x pistonball in the "
        f"same run (goals >= 20,000 and >= 10x: {'met' if speed_met else 'NOT met'}).",
        f"- Resident memory over {m['steps']:,} steps of 1v1 with random actions: {m['rss_mib_after_10k']:.1f} MiB "
        f"after 10,000 steps, {m['rss_mib_end']:.1f} MiB at the end ({m['growth']:+.2%}; goal within 10%: "
        f"{'met' if goals['memory_within_10_percent'] else 'NOT met'}).",
    ]
    return "\n".join(lines)


def wmr(w: dict) -> str:
    s = w["env_steps_per_s"]
    return (
        f"nominal {s['nominal/tabular']:,.0f} steps/s (tabular obs), {s['nominal/vector']:,.0f} (vector); "
        f'"real" {s["real/tabular"]:,.0f} and {s["real/vector"]:,.0f}.'
    )


def tournament(t: dict) -> str:
    lines = [
        f"{t['tournament']['matches']} matches of {t['tournament']['rounds_per_match']} rounds (the demo's design, "
        "all learning), each backend into a fresh store:",
        "",
        "| backend | wall time | rounds/s | matches/min |",
        "|---|---|---|---|",
    ]
    for key in ("local_1", "local_2", "ray_2"):
        x = t[key]
        if "error" in x:
            lines.append(f"| {key} | {x['error']} | - | - |")
        else:
            lines.append(f"| {key} | {x['wall_s']:.1f} s | {x['rounds_per_s']:.1f} | {x['matches_per_min']:.1f} |")
    same = "the same" if t["leaderboards_equal"] else "NOT the same"
    lines += [
        "",
        f"- The leaderboard JSON is {same} for every backend. Ray's wall time includes starting a local Ray.",
        f"- `make demo`'s tournament: {t['demo_tournament_s']:.0f} s in the benchmark's process (goal < 120 s: "
        f"{'met' if t['demo_tournament_s'] < 120 else 'NOT met'}); as its command, in a fresh process: "
        f"{t['demo_command']['wall_s']:.0f} s wall clock, {t['demo_command']['cpu_s']:.0f} s of CPU.",
    ]
    return "\n".join(lines)


def readme_timings(t: dict) -> str:
    """The README's one timing: its main job, as measured by benchmarks/bench_tournament.py."""
    demo = t["demo_command"]
    return (
        f"Measured on this 2-core machine (`benchmarks/bench_tournament.py`), the demo's tournament (18 matches of "
        f"10 rounds, 2 workers) takes {demo['wall_s']:.0f} s wall clock and {demo['cpu_s']:.0f} s of CPU; the first "
        "`make demo` also installs the package and its dependencies."
    )


def quick(q: dict) -> str:
    """Every ``reproduce NAME --quick``: wall clock and CPU seconds, against the one-minute goal."""
    lines = ["| `reproduce NAME --quick` | wall time | CPU time | goal |", "|---|---|---|---|"]
    for name, run in q["runs"].items():
        met = "met" if run["wall_s"] < q["goal_wall_s"] else "NOT met"
        lines.append(f"| {name} | {run['wall_s']:.0f} s | {run['cpu_s']:.0f} s | < {q['goal_wall_s']:.0f} s: {met} |")
    lines += ["", f"- {q['conditions']}"]
    return "\n".join(lines)


def evaluate(e: dict) -> str:
    """``evaluate SPEC`` over the whole suite and ``--quick``: wall clock and CPU seconds against the goals."""
    goals = e["goal_wall_s"]
    lines = ["| `evaluate SPEC` | suite | wall time | CPU time | goal |", "|---|---|---|---|---|"]
    for spec, sizes in e["runs"].items():
        for size, run in sizes.items():
            met = "met" if run["wall_s"] < goals[size] else "NOT met"
            lines.append(
                f"| {spec} | {size} | {run['wall_s']:.0f} s | {run['cpu_s']:.0f} s | < {goals[size]:.0f} s: {met} |"
            )
    lines += ["", f"- {e['conditions']}"]
    return "\n".join(lines)


def speed(d: dict) -> str:
    """Issues 12 and 18's goals: decisions beside epsilon-greedy, the arena beside pistonball, a full match."""
    dec, arena, match, goals = d["decisions"], d["arena"], d["match"], d["goals"]
    rates, ratios = dec["act_learn_per_s"], dec["ratio_to_epsilon_greedy"]
    lines = ["| agent | act + learn /s | x epsilon-greedy |", "|---|---|---|"]
    lines += [f"| {k} | {rates[k]:,.0f} | {ratios[k]:.2f} |" for k in sorted(rates)]
    lines += ["", "| env (paper observations and actions) | agent-steps/s | x pistonball | goal |", "|---|---|---|---|"]
    lines.append(f"| pistonball_v6 (anchor) | {arena['pistonball_v6_agent_steps_per_s']:,.0f} | 1 | |")
    want = {"1v1": 30, "1v4": 25}
    for key, rate in arena["tank_arena_paper_agent_steps_per_s"].items():
        goal = f">= {want[key]}x" if key in want else ""
        lines.append(f"| tank_arena {key} | {rate:,.0f} | {arena['ratio_to_pistonball'][key]:.1f} | {goal} |")
    steps = match["env_steps_per_s"]
    met = {k: "met" if v else "NOT met" for k, v in goals.items()}
    lines += [
        "",
        f"- MADM (`madm`) act + learn at {ratios['madm']:.2f}x epsilon-greedy's rate (goal >= 0.5x: "
        f"{met['madm_at_least_half_epsilon_greedy']}); AE-MADM (`ae-madm`) at {ratios['ae-madm']:.2f}x (goal >= "
        f"0.6x: {met['ae_madm_at_least_0.6x_epsilon_greedy']}; `ae` alone: {ratios['ae']:.2f}x).",
        f"- The arena, 1v1: {arena['ratio_to_pistonball']['1v1']:.1f}x pistonball (goal >= 30x: "
        f"{met['arena_1v1_at_least_30x_pistonball']}); 1v4: {arena['ratio_to_pistonball']['1v4']:.1f}x (goal >= "
        f"25x: {met['arena_1v4_at_least_25x_pistonball']}).",
        f"- A full match, AE-MADM against epsilon-decreasing, both learning: "
        f"{match['ae_madm_vs_epsilon_decreasing_rounds_per_s']:.1f} rounds/s "
        f"({steps['ae_madm_vs_epsilon_decreasing']:,.0f} env steps/s); the same match with random actions: "
        f"{match['random_actions_rounds_per_s']:.1f} rounds/s "
        f"({steps['random_actions']:,.0f} env steps/s; random robots' rounds run longer).",
    ]
    return "\n".join(lines)


SECTIONS = {
    "core-benchmark": ("core", core),
    "tank-benchmark": ("tank_arena", tank),
    "wmr-benchmark": ("wmr", wmr),
    "tournament-benchmark": ("tournament", tournament),
    "speed-benchmark": ("speed", speed),
    "quick-benchmark": ("quick", quick),
    "evaluate-benchmark": ("evaluate", evaluate),
}


#: the README's timings: every time it states comes from a benchmark's JSON
README_SECTIONS = {"readme-timings": ("tournament", readme_timings)}


def _fill(path: Path, sections: dict) -> None:
    text = path.read_text()
    for name, (file, make) in sections.items():
        data = json.loads((DOCS / "benchmarks" / f"{file}.json").read_text())
        pattern = re.compile(rf"(<!-- {name} -->\n).*?(<!-- /{name} -->)", re.S)
        if not pattern.search(text):
            raise SystemExit(f"{path.name} has no <!-- {name} --> markers")
        body = make(data)
        text = pattern.sub(lambda m, body=body: m.group(1) + body + "\n" + m.group(2), text)
    path.write_text(text)


def main() -> None:
    _fill(DOCS / "benchmarks.md", SECTIONS)
    _fill(DOCS.parent / "README.md", README_SECTIONS)


if __name__ == "__main__":
    main()
