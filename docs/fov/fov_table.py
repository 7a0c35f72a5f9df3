#!/usr/bin/env python3
"""The limited field-of-view study (issue 19) from a `quadloop montecarlo` batch of
config/montecarlo_fov.yaml (run with /usr/bin/python3):

  /usr/bin/python3 docs/fov/fov_table.py BATCH_DIR [OUT_DIR]

Per cell (heading mode x world x field of view) it prints and writes to OUT_DIR/fov_table.csv:
flights, reached the goal (count, rate, Wilson 95 % interval), crashed, stuck and timed out, the
restricted mean time to goal (a flight that did not reach the goal counts as mission.max_time,
60 s), the seen fractions (mean and minimum over flights; flights without fast path left out of
the fast one), the cells entered fast before they were known free (summed), and the mean planning
wall time per re-plan (machine-dependent, from the trial lines' timing block).

Then the pre-registered primary comparison (config/montecarlo_fov.yaml, fixed before the study's
seeds were flown): planned vs velocity at 90 degrees, both worlds pooled (trial k of both
variants flies the same seed, world and wind), outcome the restricted time to goal: the paired
difference, its 95 % t interval and the two-sided paired t test (printed with the exact McNemar
test of "did not reach the goal" on the same pairs). Secondaries: the same per world and field
of view for planned vs velocity, planned vs fixed and velocity vs fixed.

Plots: OUT_DIR/fov_goal_rate.png (goal rate with its interval against the field of view, one line
per heading mode, one panel per world) and OUT_DIR/fov_time.png (restricted mean time to goal)."""
import csv
import json
import math
import os
import statistics
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

MAX_TIME = 60.0
Z = 1.959963984540054


def wilson(k, n):
    if n == 0:
        return (float("nan"), float("nan"))
    p = k / n
    d = 1 + Z * Z / n
    c = p + Z * Z / (2 * n)
    h = Z * math.sqrt(p * (1 - p) / n + Z * Z / (4 * n * n))
    return ((c - h) / d, (c + h) / d)


def binom_cdf(k, n):
    return sum(math.comb(n, i) for i in range(k + 1)) / 2.0**n


def mcnemar(b, c):
    """Exact two-sided McNemar p (doubled binomial tail, capped at 1)."""
    if b + c == 0:
        return 1.0
    return min(1.0, 2.0 * binom_cdf(min(b, c), b + c))


def betacf(a, b, x):
    """Continued fraction of the regularised incomplete beta (Numerical Recipes 6.4)."""
    qab, qap, qam = a + b, a + 1.0, a - 1.0
    c, d = 1.0, 1.0 - qab * x / qap
    d = 1.0 / (d if abs(d) > 1e-300 else 1e-300)
    h = d
    for m in range(1, 300):
        m2 = 2 * m
        aa = m * (b - m) * x / ((qam + m2) * (a + m2))
        d = 1.0 + aa * d
        d = 1.0 / (d if abs(d) > 1e-300 else 1e-300)
        c = 1.0 + aa / c if abs(1.0 + aa / c) > 1e-300 else 1e-300
        h *= d * c
        aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2))
        d = 1.0 + aa * d
        d = 1.0 / (d if abs(d) > 1e-300 else 1e-300)
        c = 1.0 + aa / c if abs(1.0 + aa / c) > 1e-300 else 1e-300
        delta = d * c
        h *= delta
        if abs(delta - 1.0) < 1e-14:
            break
    return h


def betainc(a, b, x):
    if x <= 0.0:
        return 0.0
    if x >= 1.0:
        return 1.0
    lbt = math.lgamma(a + b) - math.lgamma(a) - math.lgamma(b) + a * math.log(x) + \
        b * math.log(1.0 - x)
    if x < (a + 1.0) / (a + b + 2.0):
        return math.exp(lbt) * betacf(a, b, x) / a
    return 1.0 - math.exp(lbt) * betacf(b, a, 1.0 - x) / b


def t_two_sided_p(t, df):
    """P(|T| >= |t|) for Student's t with df degrees of freedom."""
    return betainc(0.5 * df, 0.5, df / (df + t * t))


def t_quantile_975(df):
    lo, hi = 0.0, 50.0
    for _ in range(100):  # bisection on the two-sided p = 0.05
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if t_two_sided_p(mid, df) > 0.05 else (lo, mid)
    return 0.5 * (lo + hi)


def t_interval(xs):
    """Mean, 95 % t interval and two-sided paired t-test p of the differences xs."""
    n = len(xs)
    if n < 2:
        return (float("nan"),) * 4
    m = statistics.mean(xs)
    s = statistics.stdev(xs)
    if s == 0.0:
        return (m, m, m, 1.0 if m == 0.0 else 0.0)
    se = s / math.sqrt(n)
    h = t_quantile_975(n - 1) * se
    return (m, m - h, m + h, t_two_sided_p(m / se, n - 1))


def load(batch):
    sweep = json.load(open(os.path.join(batch, "sweep.json")))
    cells = [(c["variant"], c["level"]) for c in sweep["cells"]]
    trials = {}
    for line in open(os.path.join(batch, "trials.jsonl")):
        if not line.endswith("\n"):
            continue  # a line being written
        t = json.loads(line)
        trials.setdefault((t["variant"], t["level"]), {})[t["trial"]] = t
    return cells, trials


def world_fov(level):
    world, fov = level.rsplit("_fov", 1)
    return world, int(fov)


def time_to_goal(t):
    return t["time_to_goal_s"] if t["outcome"] == "goal" else MAX_TIME


def compare(trials, a, b, levels):
    """Paired failure counts and time differences of variant a against b over levels."""
    fa = fb = only_a = only_b = 0
    dt = []
    for lv in levels:
        ta, tb = trials.get((a, lv), {}), trials.get((b, lv), {})
        for k in sorted(set(ta) & set(tb)):
            xa, xb = ta[k]["outcome"] != "goal", tb[k]["outcome"] != "goal"
            fa += xa
            fb += xb
            only_a += xa and not xb
            only_b += xb and not xa
            dt.append(time_to_goal(ta[k]) - time_to_goal(tb[k]))
    return {"pairs": len(dt), "fail_a": fa, "fail_b": fb, "only_a": only_a, "only_b": only_b,
            "p": mcnemar(only_a, only_b), "dt": t_interval(dt)}


def main(batch, out_dir):
    os.makedirs(out_dir, exist_ok=True)
    cells, trials = load(batch)
    variants = list(dict.fromkeys(v for v, _ in cells))
    levels = list(dict.fromkeys(lv for _, lv in cells))
    rows = []
    for v, lv in cells:
        ts = list(trials.get((v, lv), {}).values())
        n = len(ts)
        goal = sum(t["outcome"] == "goal" for t in ts)
        seen = [t["seen_fraction"] for t in ts if t["seen_fraction"] is not None]
        fast = [t["seen_fast_fraction"] for t in ts if t["seen_fast_fraction"] is not None]
        plan_ms = [t["timing"]["planning_ms_mean"] for t in ts if t.get("timing")]
        lo, hi = wilson(goal, n)
        world, fov = world_fov(lv)
        rows.append({
            "variant": v, "world": world, "fov_deg": fov, "flights": n, "goal": goal,
            "goal_rate": goal / n if n else float("nan"), "goal_lo95": lo, "goal_hi95": hi,
            "crash": sum(t["outcome"] == "crash" for t in ts),
            "stuck": sum(t["outcome"] == "stuck" for t in ts),
            "timeout": sum(t["outcome"] == "timeout" for t in ts),
            "time_restricted_mean_s": statistics.mean(time_to_goal(t) for t in ts) if n else None,
            "seen_fraction_mean": statistics.mean(seen) if seen else None,
            "seen_fraction_min": min(seen) if seen else None,
            "seen_fast_fraction_mean": statistics.mean(fast) if fast else None,
            "seen_fast_fraction_min": min(fast) if fast else None,
            "flights_with_fast_path": len(fast),
            "unseen_fast_cell_entries": sum(t["unseen_fast_cell_entries"] for t in ts),
            "planning_ms_mean": statistics.mean(plan_ms) if plan_ms else None,
        })
    with open(os.path.join(out_dir, "fov_table.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)

    def fmt(x, spec=".3f"):
        return "-" if x is None else format(x, spec)

    print("variant   world     fov  n   goal  rate [95 % CI]        crash stuck tout  "
          "time_s  seen(mean/min)  seen_fast(mean/min, n)  unseen_fast  plan_ms")
    for r in rows:
        print(f"{r['variant']:9s} {r['world']:9s} {r['fov_deg']:3d} {r['flights']:3d} "
              f"{r['goal']:4d}  {r['goal_rate']:.2f} [{r['goal_lo95']:.2f}, {r['goal_hi95']:.2f}]"
              f"   {r['crash']:5d} {r['stuck']:5d} {r['timeout']:4d}  "
              f"{fmt(r['time_restricted_mean_s'], '6.2f')}  "
              f"{fmt(r['seen_fraction_mean'])}/{fmt(r['seen_fraction_min'])}     "
              f"{fmt(r['seen_fast_fraction_mean'])}/{fmt(r['seen_fast_fraction_min'])}, "
              f"{r['flights_with_fast_path']:3d}      {r['unseen_fast_cell_entries']:5d}   "
              f"{fmt(r['planning_ms_mean'], '.1f')}")

    def show(tag, a, b, lvs):
        c = compare(trials, a, b, lvs)
        m, lo, hi, pt = c["dt"]
        print(f"[{tag}] {a} vs {b} at {','.join(lvs)}: {c['pairs']} pairs, did not reach the goal "
              f"{c['fail_a']} vs {c['fail_b']}, discordant {c['only_a']} vs {c['only_b']}, exact "
              f"McNemar p = {c['p']:.3g}; time to goal (restricted) {a} - {b} {m:+.2f} s "
              f"[{lo:+.2f}, {hi:+.2f}], paired t p = {pt:.3g}")

    fov90 = [lv for lv in levels if world_fov(lv)[1] == 90]
    if "planned" in variants and "velocity" in variants and fov90:
        show("primary", "planned", "velocity", fov90)
    for a, b in (("planned", "velocity"), ("planned", "fixed"), ("velocity", "fixed")):
        if a in variants and b in variants:
            for lv in levels:
                show("secondary", a, b, [lv])

    worlds = list(dict.fromkeys(world_fov(lv)[0] for lv in levels))
    for key, name, ylabel in (("goal_rate", "fov_goal_rate.png", "reached the goal"),
                              ("time_restricted_mean_s", "fov_time.png",
                               "time to goal, s (restricted: failures at 60 s)")):
        fig, axes = plt.subplots(1, len(worlds), figsize=(5.5 * len(worlds), 4), squeeze=False)
        for ax, world in zip(axes[0], worlds):
            for v in variants:
                rs = sorted((r for r in rows if r["variant"] == v and r["world"] == world),
                            key=lambda r: r["fov_deg"])
                x = [r["fov_deg"] for r in rs]
                y = [r[key] for r in rs]
                if key == "goal_rate":
                    err = [[r["goal_rate"] - r["goal_lo95"] for r in rs],
                           [r["goal_hi95"] - r["goal_rate"] for r in rs]]
                    ax.errorbar(x, y, yerr=err, marker="o", capsize=3, label=v)
                else:
                    ax.plot(x, y, marker="o", label=v)
            ax.set_title(world)
            ax.set_xlabel("lidar field of view, deg")
            ax.set_ylabel(ylabel)
            ax.set_xticks(sorted({r["fov_deg"] for r in rows}))
            ax.grid(alpha=0.3)
            ax.legend()
        fig.tight_layout()
        fig.savefig(os.path.join(out_dir, name), dpi=110)
        plt.close(fig)
    print(f"wrote {out_dir}/fov_table.csv, fov_goal_rate.png, fov_time.png")


if __name__ == "__main__":
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2] if len(sys.argv) == 3 else "docs/fov")
