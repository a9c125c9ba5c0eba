#!/usr/bin/env python3
"""Markdown tables for docs/benchmarks.md from the CLI's JSON outputs.

  robustness --count N --seed S --out pg.json   ->  scripts/benchmarks_table.py proving-ground pg.json
  bench-cancel --out cancel.json                ->  scripts/benchmarks_table.py cancel cancel.json
  robustness --faults --out faults.json         ->  scripts/benchmarks_table.py faults faults.json
  scripts/clock-offsets.sh CLI > offsets.json   ->  scripts/benchmarks_table.py clock-offsets offsets.json

Only the standard library: the figures come from the JSON, nothing is recomputed here except
the per-survey rows' worst offset.
"""
import json
import sys

METRICS = [
    ("offset_error_ms", "clock-offset error, ms (all sessions)"),
    ("offset_error_rtk_stage_ms", "the same, of the RTK stage's offset (before the coarse graph)"),
    ("offset_error_unflagged_ms", "clock-offset error, ms (unflagged)"),
    ("rtk_fit_m", "RTK self-check misfit on fixed epochs, m"),
    ("session_ate_m", "session ATE, m (all)"),
    ("session_ate_unflagged_m", "session ATE, m (unflagged)"),
    ("session_ate_rtk_ok_m", "session ATE, m (RTK status ok)"),
    ("awd_ratio_unflagged", "AWD ÷ truth-pose floor (unflagged surveys)"),
]

COUNTS = [
    "unflagged_sessions_ate_over_0.2m",
    "unflagged_surveys_awd_over_1.5",
    "unflagged_surveys_worse_than_raw_and_rtk_only",
    "overlapping_pairs",
    "connected_pairs",
    "overlapping_pairs_relief_le_10m",
    "connected_pairs_relief_le_10m",
    "surveys",
]


def number(value):
    return "–" if value is None else f"{value:.4g}"


def proving_ground(path):
    data = json.load(open(path))
    summary = data["summary"]
    print("| metric | n | worst | p95 | median |")
    print("|---|---|---|---|---|")
    for key, label in METRICS:
        if key not in summary:  # runs before the coarse graph corrected offsets lack it
            continue
        m = summary[key]
        print(f"| {label} | {m.get('n', 0)} | {number(m.get('worst'))} | "
              f"{number(m.get('p95'))} | {number(m.get('median'))} |")
    print()
    for key in COUNTS:
        print(f"- {key}: {summary.get(key)}")
    flagged = sum(1 for s in data["surveys"] if s.get("flagged"))
    print(f"- flagged surveys: {flagged}")
    codes = {}
    for s in data["surveys"]:
        for f in s.get("flags", []):
            code = f.get("code") if isinstance(f, dict) else str(f).split(":")[0]
            codes[code] = codes.get(code, 0) + 1
    print("- flags raised: " + ", ".join(f"{c} {n}" for c, n in sorted(codes.items())))
    print()
    print("| survey | sessions | ATE m | raw m | RTK-only m | AWD ÷ floor | worst offset ms "
          "| pairs connected | flagged |")
    print("|---|---|---|---|---|---|---|---|---|")
    for s in data["surveys"]:
        if "error" in s:
            print(f"| {s['survey']} | error: {s['error']} |||||||")
            continue
        worst = max((x.get("offset_error_ms") or 0.0) for x in s["sessions"])
        print(f"| {s['survey']} | {len(s['sessions'])} | {s['ate_m']:.3f} | {s['ate_raw_m']:.3f} "
              f"| {s['ate_rtk_only_m']:.3f} | {s['awd_ratio']:.2f} | {worst:.1f} "
              f"| {s['connected_pairs']}/{s['overlapping_pairs']} | "
              f"{'yes' if s['flagged'] else ''} |")


def cancel(path):
    rows = json.load(open(path))
    print("| stage | stage duration s | presses | median s | max s |")
    print("|---|---|---|---|---|")
    for r in rows:
        if "error" in r:
            print(f"| {r['stage']} | error: {r['error']} ||||")
            continue
        print(f"| {r['stage']} | {r['duration_s']:.2f} | {len(r['latencies_s'])} | "
              f"{number(r.get('median_s'))} | {number(r.get('max_s'))} |")


def faults(path):
    rows = json.load(open(path))
    if not rows:
        return
    name = rows[0]["faulty_session"]
    print(f"| fault | {name} ATE | {name} status | its flags | others' ATE (clean) "
          "| others, worst ÷ clean |")
    print("|---|---|---|---|---|---|")
    for r in rows:
        faulty = r["ate_m"].index(r["faulty_ate_m"])
        others = " / ".join(f"{a:.3f} ({c:.3f})" for i, (a, c) in
                            enumerate(zip(r["ate_m"], r["clean_ate_m"])) if i != faulty)
        own = sorted({f.split(":")[0] for f in r["flags"]
                      if f.split(": ", 1)[-1].startswith(name + ":")})
        print(f"| {r['fault']} | {r['faulty_ate_m']:.3f} | {r['faulty_status']} | "
              f"{', '.join(own) or '–'} | {others} | {r['others_worst_ratio']:.2f} |")


def quantiles(values):
    """n, worst, p95, median with the proving ground's convention (nearest rank)."""
    v = sorted(values)
    at = lambda q: v[min(len(v) - 1, int(q * (len(v) - 1) + 0.5))]
    return len(v), v[-1], at(0.95), at(0.5)


def clock_offsets(path):
    """The clock-offset error of every cached proving-ground session, used and per estimator."""
    surveys = json.load(open(path))
    used, sigma_ratio, by_source, covered_badly = [], [], {}, 0
    for survey in surveys:
        for s in survey["sessions"]:
            truth = s["truth_offset_s"]
            error_ms = 1000 * abs(s["time_offset_s"] - truth)
            sigma_ms = 1000 * s["time_offset_sigma_s"]
            used.append(error_ms)
            sigma_ratio.append(error_ms / max(sigma_ms, 1e-9))
            covered_badly += error_ms > 20 and sigma_ms <= 20
            seen = set()
            for c in s["clock_search"]["candidates"]:
                if c["source"] in seen or c["source"] == "correlation":
                    continue
                seen.add(c["source"])
                by_source.setdefault(c["source"], []).append(1000 * abs(c["offset_s"] - truth))
    print("| estimate | n | within 1 s | worst ms | p95 ms | median ms |")
    print("|---|---|---|---|---|---|")
    n, worst, p95, median = quantiles(used)
    print(f"| used | {n} | {n} | {worst:.1f} | {p95:.1f} | {median:.1f} |")
    for source, errors in by_source.items():
        near = [e for e in errors if e < 1000]
        if not near:
            continue
        _, worst, p95, median = quantiles(near)
        print(f"| {source} | {len(errors)} | {len(near)} | {worst:.1f} | {p95:.1f} | {median:.1f} |")
    _, worst, p95, _ = quantiles(sigma_ratio)
    print(f"\n- |error| / σ: p95 {p95:.2f}, worst {worst:.2f}")
    print(f"- sessions over 20 ms: {sum(e > 20 for e in used)}, of them with σ ≤ 20 ms: "
          f"{covered_badly}")


TABLES = {"proving-ground": proving_ground, "cancel": cancel, "faults": faults,
          "clock-offsets": clock_offsets}

if __name__ == "__main__":
    if len(sys.argv) != 3 or sys.argv[1] not in TABLES:
        sys.exit(__doc__)
    TABLES[sys.argv[1]](sys.argv[2])
