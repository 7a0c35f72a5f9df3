#!/usr/bin/env python3
"""Plots of one `quadloop montecarlo` batch directory (run with /usr/bin/python3, Debian's
matplotlib; `quadloop montecarlo` and `quadloop plot DIR` call it):

  montecarlo_paths.png       top-down map per variant: every flown path (decimated xy from
                             trials.jsonl), coloured by wind level, crashes marked in red,
                             the marker's shape giving the crash cause.
  montecarlo_funnels.png     per variant (side by side) and level: the tracking-error funnel
                             along the route (band p50..p99 over trials of the per-bin maximum
                             error) against the mean reference clearance there; the cell's
                             predicted 3-sigma radius and the empirical p99.7 of the error over
                             all its samples; the worst-case bound where it applies
                             (funnel_bound_valid). Where the band reaches the clearance, flights
                             crash.
  montecarlo_crash_rate.png  crash rate per (variant, wind level) as bars stacked by crash cause
                             (sim/loop/crash_cause.h), with the Wilson 95 % interval of the total.

Reads sweep.json, trials.jsonl, summary.json and funnels.csv (aggregates: `quadloop plot DIR`
recomputes them first)."""
import csv
import json
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.transforms as mtransforms  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from world_geoms import draw_geoms, read_geoms  # noqa: E402

HULL_RADIUS_M = 0.35  # vehicle collision radius: contact below this clearance

# Crash causes in their order of precedence (sim/loop/crash_cause.h), with their plot colours;
# "unclassified": crash lines of older versions, which carry no crash_cause.
CAUSES = ["fallback", "reference_unsafe", "overpowered", "tracking"]
CAUSE_COLOR = {"fallback": "tab:purple", "reference_unsafe": "tab:red",
               "overpowered": "tab:orange", "tracking": "tab:blue", "unclassified": "0.6"}
# Crash markers of the path maps (red; the paths are coloured by level).
CAUSE_MARKER = {"fallback": "s", "reference_unsafe": "x", "overpowered": "^", "tracking": "o",
                "unclassified": "+"}


def read_trials(path):
    out = []
    with open(path) as f:
        for line in f:
            if not line.endswith("\n"):
                break  # truncated last line of a killed run
            line = line.strip()
            if line:
                out.append(json.loads(line))
    return out


def fnum(s):
    return float(s) if s not in ("", None) else float("nan")


def main(out_dir):
    sweep = json.load(open(os.path.join(out_dir, "sweep.json")))
    summary = json.load(open(os.path.join(out_dir, "summary.json")))
    trials = read_trials(os.path.join(out_dir, "trials.jsonl"))
    variants = [v["name"] for v in sweep["sweep"]["variants"]]
    levels = [lv["name"] for lv in sweep["sweep"]["levels"]]
    cfg = sweep["cells"][0]["config"]
    geoms = read_geoms(cfg["world"])
    altitude = cfg["loop"]["altitude_m"]
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    level_color = {lv: colors[i % len(colors)] for i, lv in enumerate(levels)}

    # (1) Top-down map per variant.
    fig, axes = plt.subplots(len(variants), 1, figsize=(14, 3.4 * len(variants)), squeeze=False)
    for ax, v in zip(axes[:, 0], variants):
        draw_geoms(ax, geoms, altitude=altitude)
        n = crashes = 0
        for t in trials:
            if t["variant"] != v or not t.get("path_xy"):
                continue
            n += 1
            xs = [p[0] for p in t["path_xy"]]
            ys = [p[1] for p in t["path_xy"]]
            ax.plot(xs, ys, lw=0.5, alpha=0.35, color=level_color.get(t["level"], "k"))
            if t["outcome"] == "crash" and t.get("final_xy"):
                crashes += 1
                cause = t.get("crash_cause", "unclassified")
                ax.plot(*t["final_xy"], CAUSE_MARKER.get(cause, "+"), color="red", mfc="none",
                        ms=6, mew=1.5, zorder=5)
        for lv in levels:
            ax.plot([], [], color=level_color[lv], label=lv)
        for cause in CAUSES:
            ax.plot([], [], CAUSE_MARKER[cause], color="red", mfc="none", mew=1.5,
                    label=f"crash: {cause}")
        ax.set_aspect("equal")
        ax.set_ylabel("y (m)")
        ax.set_title(f"{v}: {n} flights, {crashes} crashes", fontsize=10)
        ax.legend(loc="upper left", fontsize=7, ncol=len(levels) + len(CAUSES))
    axes[-1, 0].set_xlabel("x (m)")
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "montecarlo_paths.png"), dpi=110)
    plt.close(fig)

    # (2) Funnels along the route.
    rows = list(csv.DictReader(open(os.path.join(out_dir, "funnels.csv"))))
    cells_by_key = {(c["variant"], c["level"]): c for c in summary["cells"]}
    fig, axes = plt.subplots(len(levels), len(variants), figsize=(4.6 * len(variants),
                             2.6 * len(levels)), squeeze=False, sharex=True, sharey="row")
    for i, lv in enumerate(levels):
        for k, v in enumerate(variants):
            ax = axes[i, k]
            r = [x for x in rows if x["variant"] == v and x["level"] == lv]
            s = [(fnum(x["s_lo"]) + fnum(x["s_hi"])) / 2 for x in r]
            p50 = [fnum(x["tracking_p50_m"]) for x in r]
            p90 = [fnum(x["tracking_p90_m"]) for x in r]
            p99 = [fnum(x["tracking_p99_m"]) for x in r]
            clr = [fnum(x["ref_clearance_mean_m"]) - HULL_RADIUS_M for x in r]
            bound = [fnum(x["funnel_bound_m"]) for x in r]
            ax.fill_between(s, p50, p99, color="tab:blue", alpha=0.3, lw=0,
                            label="tracking error p50..p99")
            ax.plot(s, p90, color="tab:blue", lw=0.8, label="p90")
            ax.plot(s, clr, color="tab:green", lw=1.0,
                    label="mean ref. clearance - hull radius")
            cell = cells_by_key.get((v, lv), {})
            valid = cell.get("funnel_bound_valid", False)
            if valid:
                ax.plot(s, bound, "--", color="tab:red", lw=0.8, label="worst-case bound (valid)")
            else:
                bound = []
                ax.text(0.02, 0.92, "bound not valid (outside authority)", fontsize=6,
                        color="tab:red", transform=ax.transAxes)
            pred = cell.get("funnel_predicted_3sigma_m")
            emp = cell.get("tracking_p997_m")
            if pred is not None:
                ax.axhline(pred, color="tab:orange", lw=1.0, ls=":", label="predicted 3-sigma")
            if emp is not None:
                ax.axhline(emp, color="tab:purple", lw=1.0, ls="-.",
                           label="empirical p99.7 (all samples)")
            # Room for the bound and the clearance; a p99 spike beyond is clipped.
            finite = [x for x in bound + clr + [pred or 0.0, emp or 0.0] if x == x]
            ax.set_ylim(0, 1.15 * max(finite + [0.5]))
            if i == 0:
                ax.set_title(v, fontsize=10)
            if k == 0:
                ax.set_ylabel(f"{lv}\nerror / clearance (m)", fontsize=8)
            if i == len(levels) - 1:
                ax.set_xlabel("progress s along start -> goal")
    axes[0, 0].legend(fontsize=6, loc="upper right")
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "montecarlo_funnels.png"), dpi=110)
    plt.close(fig)

    # (3) Crash rate per (variant, level): bars stacked by cause, Wilson interval of the total.
    cells = {(c["variant"], c["level"]): c for c in summary["cells"]}
    nv = max(1, len(variants))
    width = 0.8 / nv
    fig, ax = plt.subplots(figsize=(max(7.0, 1.0 + 0.9 * nv * len(levels)), 4.4))
    ticks, tick_labels = [], []
    for i, lv in enumerate(levels):
        for k, v in enumerate(variants):
            c = cells.get((v, lv))
            x = i + (k - (nv - 1) / 2) * width
            ticks.append(x)
            tick_labels.append(v)
            if not c or c["trials"] == 0:
                continue
            n = c["trials"]
            bottom = 0.0
            for cause in CAUSES:
                # Counts over trials (the rate keys are null for an empty cell).
                h = c.get(f"crash_{cause}", 0) / n
                ax.bar(x, h, width * 0.9, bottom=bottom, color=CAUSE_COLOR[cause], lw=0)
                bottom += h
            rest = c["crash_rate"] - bottom  # crashes without a cause (older lines)
            if rest > 1e-12:
                ax.bar(x, rest, width * 0.9, bottom=bottom, color=CAUSE_COLOR["unclassified"],
                       lw=0)
            lo, hi = c["crash_rate_ci95"]
            ax.errorbar(x, c["crash_rate"], yerr=[[c["crash_rate"] - lo], [hi - c["crash_rate"]]],
                        fmt="_", color="k", ms=10, capsize=3, lw=1)
        ax.text(i, 1.0, lv, ha="center", va="bottom", fontsize=9, fontweight="bold",
                transform=mtransforms.blended_transform_factory(ax.transData, ax.transAxes))
        if i > 0:
            ax.axvline(i - 0.5, color="0.8", lw=0.8)
    ax.set_xticks(ticks)
    ax.set_xticklabels(tick_labels, rotation=25, ha="right", fontsize=7)
    ax.set_xlim(-0.5, len(levels) - 0.5)
    ax.set_ylabel("crash rate (total: Wilson 95 % interval)")
    n = max((c["trials"] for c in summary["cells"]), default=0)
    ax.set_title(f"crash rate per planner and wind level by cause, up to {n} trials per cell",
                 fontsize=10, pad=18)
    ax.set_ylim(0.0, 1.02)
    handles = [Patch(color=CAUSE_COLOR[cause], label=cause) for cause in CAUSES]
    if any(c["crashes"] > sum(c.get(f"crash_{x}", 0) for x in CAUSES) for c in summary["cells"]):
        handles.append(Patch(color=CAUSE_COLOR["unclassified"], label="unclassified (older lines)"))
    handles.append(Line2D([], [], color="k", marker="_", ms=10, lw=1,
                          label="total, Wilson 95 % interval"))
    ax.legend(handles=handles, fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    ax.grid(alpha=0.3, axis="y")
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "montecarlo_crash_rate.png"), dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: plot_montecarlo.py DIR")
    main(sys.argv[1])
