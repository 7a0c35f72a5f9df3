#!/usr/bin/env python3
"""Clearance at each gate of a `quadloop montecarlo` batch of config/montecarlo_uncertainty.yaml,
and the figures issue 15 asks to be shown (run with /usr/bin/python3):

  /usr/bin/python3 docs/uncertainty/gate_clearance.py BATCH_DIR [OUT_DIR]

Clearance at a gate: the smallest flown clearance (vehicle centre to obstacle surface, the
trial line's funnel_clearance_min_m; funnel_ref_clearance_min_m for the reference) over the
progress bins (50 along start -> goal) that meet [x_gate - 0.4 m, x_gate + 0.4 m]. Gates:
worlds/gaps.xml x = 7, 21, 35 (2.0 / 2.5 / 2.2 m wide), worlds/corridor.xml x = 9.5, 29, 33
(1.3 / 1.4 / 1.4 m); both worlds run from x = 1 to x = 39 along y = 0.

Writes OUT_DIR/gate_clearance.png (box plots per level, gate and variant), gate_clearance.csv,
and prints: per calm level the median gate clearance of every variant and the difference of
search_cc_auto to search; the calm time to goal of every variant and the speed-matched arm's
ratio to search_cc_auto; the primary comparison and its secondary outcome from summary.json."""
import csv
import json
import os
import statistics
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

GATES = {"gaps.xml": [7.0, 21.0, 35.0], "corridor.xml": [9.5, 29.0, 33.0]}
X0, X1, BINS, HALF = 1.0, 39.0, 50, 0.4


def gate_bins(xg):
    out = []
    for b in range(BINS):
        lo = X0 + (X1 - X0) * b / BINS
        hi = X0 + (X1 - X0) * (b + 1) / BINS
        if hi >= xg - HALF and lo <= xg + HALF:
            out.append(b)
    return out


def at_gate(arr, xg):
    vals = [arr[b] for b in gate_bins(xg) if b < len(arr) and arr[b] is not None]
    return min(vals) if vals else None


def main(batch, out_dir):
    os.makedirs(out_dir, exist_ok=True)
    sweep = json.load(open(os.path.join(batch, "sweep.json")))
    summary = json.load(open(os.path.join(batch, "summary.json")))
    world = {}
    for c in sweep["cells"]:
        world[(c["variant"], c["level"])] = os.path.basename(c["config"]["world"])
    variants = list(dict.fromkeys(c["variant"] for c in sweep["cells"]))
    levels = list(dict.fromkeys(c["level"] for c in sweep["cells"]))
    flown, ref = {}, {}
    tightest = {}  # (variant, level) -> each flight's smallest flown clearance over its gates
    for line in open(os.path.join(batch, "trials.jsonl")):
        if not line.endswith("\n"):
            continue
        t = json.loads(line)
        key = (t["variant"], t["level"])
        gates = GATES.get(world.get(key, ""), [])
        fc = t.get("funnel_clearance_min_m")
        rc = t.get("funnel_ref_clearance_min_m")
        at_gates = []
        for g, xg in enumerate(gates):
            if fc:
                v = at_gate(fc, xg)
                if v is not None:
                    flown.setdefault(key + (g,), []).append(v)
                    at_gates.append(v)
            if rc:
                v = at_gate(rc, xg)
                if v is not None:
                    ref.setdefault(key + (g,), []).append(v)
        if gates and len(at_gates) == len(gates):
            tightest.setdefault(key, []).append(min(at_gates))
    rows = []
    for lv in levels:
        for v in variants:
            for g in range(3):
                f = flown.get((v, lv, g), [])
                r = ref.get((v, lv, g), [])
                if not f:
                    continue
                rows.append({"level": lv, "variant": v, "gate": g + 1, "n": len(f),
                             "flown_p50_m": statistics.median(f), "flown_min_m": min(f),
                             "ref_p50_m": statistics.median(r) if r else float("nan")})
    with open(os.path.join(out_dir, "gate_clearance.csv"), "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0].keys()))
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{x:.4f}" if isinstance(x, float) else x) for k, x in r.items()})

    fig, axes = plt.subplots(1, len(levels), figsize=(3.6 * len(levels), 4.0), squeeze=False,
                             sharey=True)
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for i, lv in enumerate(levels):
        ax = axes[0, i]
        for k, v in enumerate(variants):
            data = [flown.get((v, lv, g), []) for g in range(3)]
            pos = [g + (k - (len(variants) - 1) / 2) * 0.16 for g in range(3)]
            keep = [(p, d) for p, d in zip(pos, data) if d]
            if not keep:
                continue
            bp = ax.boxplot([d for _, d in keep], positions=[p for p, _ in keep], widths=0.13,
                            patch_artist=True, showfliers=False)
            for b in bp["boxes"]:
                b.set_facecolor(colors[k % len(colors)])
                b.set_alpha(0.6)
            ax.plot([], [], color=colors[k % len(colors)], lw=6, alpha=0.6, label=v)
        ax.axhline(0.35, color="tab:red", lw=0.8, ls="--", label="hull radius (contact)")
        ax.set_xticks(range(3))
        ax.set_xticklabels(["gate 1", "gate 2", "gate 3"])
        ax.set_title(lv, fontsize=9)
        if i == 0:
            ax.set_ylabel("flown clearance at the gate (m)")
    axes[0, 0].legend(fontsize=6, loc="lower left")
    fig.suptitle("clearance at each gate (box: p25..p75, whiskers 1.5 IQR)", fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "gate_clearance.png"), dpi=110)
    plt.close(fig)

    # The figures to show.
    cells = {(c["variant"], c["level"]): c for c in summary["cells"]}
    for lv in levels:
        if "calm" not in lv:
            continue
        print(f"[{lv}] median flown clearance at the gates (m), pooled over gates and trials:")
        pooled = {}
        for v in variants:
            allv = [x for g in range(3) for x in flown.get((v, lv, g), [])]
            if allv:
                pooled[v] = statistics.median(allv)
                per_gate = ", ".join(f"{statistics.median(flown[(v, lv, g)]):.3f}"
                                     for g in range(3) if flown.get((v, lv, g)))
                print(f"  {v:24s} pooled {pooled[v]:.3f}  per gate {per_gate}  (n={len(allv)})")
        if "search_cc_auto" in pooled and "search" in pooled:
            print(f"  search_cc_auto - search: {pooled['search_cc_auto'] - pooled['search']:+.3f} m")
            for g in range(3):
                a, b = flown.get(("search_cc_auto", lv, g)), flown.get(("search", lv, g))
                if a and b:
                    print(f"  gate {g + 1}: search_cc_auto - search "
                          f"{statistics.median(a) - statistics.median(b):+.3f} m")
        # Per flight: the clearance at its tightest gate (the smallest over the gates it flew
        # through), median over the flights.
        print(f"[{lv}] median over flights of the clearance at each flight's tightest gate (m):")
        for v in variants:
            t = tightest.get((v, lv))
            if t:
                print(f"  {v:24s} {statistics.median(t):.3f}  (n={len(t)})")
        if tightest.get(("search_cc_auto", lv)) and tightest.get(("search", lv)):
            d = (statistics.median(tightest[("search_cc_auto", lv)]) -
                 statistics.median(tightest[("search", lv)]))
            print(f"  search_cc_auto - search: {d:+.3f} m")
        print(f"[{lv}] mean time to goal (s):")
        for v in variants:
            c = cells.get((v, lv))
            if c and c.get("time_to_goal_mean_s") is not None:
                print(f"  {v:24s} {c['time_to_goal_mean_s']:.2f}  (goals {c['goals']}/{c['trials']})")
        a = cells.get(("search_speed_matched", lv))
        b = cells.get(("search_cc_auto", lv))
        if a and b and a.get("time_to_goal_mean_s") and b.get("time_to_goal_mean_s"):
            r = a["time_to_goal_mean_s"] / b["time_to_goal_mean_s"]
            print(f"  speed-matched / cc_auto: {r:.4f} ({100 * (r - 1):+.2f} %), v_max "
                  f"{a.get('planner_v_max_mps')}")
    p = summary.get("primary")
    if p:
        print(f"[primary] {p['a']} vs {p['b']} at {p['level']}: {p['pairs']} pairs, crashes "
              f"{p['crashes_a']} vs {p['crashes_b']}, discordant {p['only_a_crashed']} / "
              f"{p['only_b_crashed']}, exact McNemar p = {p['mcnemar_exact_p']:.4g}, pairs "
              f"needed (80 %) {p['pairs_needed_80pct']}")
        print(f"[secondary] min clearance {p['a']} - {p['b']}: mean "
              f"{p['min_clearance_diff_mean_m']:+.4f} m, 95 % CI "
              f"[{p['min_clearance_diff_ci95_m'][0]:+.4f}, {p['min_clearance_diff_ci95_m'][1]:+.4f}]")


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2] if len(sys.argv) > 2 else sys.argv[1])
