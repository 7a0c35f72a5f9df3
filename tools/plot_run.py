#!/usr/bin/env python3
"""Plots of one `quadloop run` output directory: run_topdown.png (world, flown path coloured by
speed, reference, re-plan targets, crash with its cause) and run_tracking.png (tracking error against the
computed funnel bound; clearances of the vehicle and of the reference). Run with /usr/bin/python3
(Debian's matplotlib)."""
import csv
import json
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from world_geoms import draw_geoms, read_geoms  # noqa: E402


def read_csv(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) if k not in ("status", "action") else r[k] for r in rows]
            for k in (rows[0].keys() if rows else [])}


def main(out_dir):
    summary = json.load(open(os.path.join(out_dir, "summary.json")))
    log = read_csv(os.path.join(out_dir, "log.csv"))
    plans = read_csv(os.path.join(out_dir, "plans.csv"))
    cfg = summary["config"]
    geoms = read_geoms(cfg["world"])

    fig, ax = plt.subplots(figsize=(14, 4.2))
    draw_geoms(ax, geoms, altitude=cfg["loop"]["altitude_m"])
    speed = [(vx * vx + vy * vy + vz * vz) ** 0.5 for vx, vy, vz in zip(log["vx"], log["vy"], log["vz"])]
    sc = ax.scatter(log["px"], log["py"], c=speed, s=1.5, cmap="viridis", label="flown (colour: speed)")
    ax.plot(log["ref_px"], log["ref_py"], "--", color="tab:red", lw=0.8, label="reference")
    if plans:
        ax.plot(plans["target_x"], plans["target_y"], "x", color="tab:orange", ms=4,
                label="planner targets")
    ax.plot(log["px"][0], log["py"][0], "o", color="tab:green", label="start")
    # The crash cause (sim/loop/crash_cause.h; absent in summaries of older versions).
    cause = summary.get("crash_cause", "unclassified")
    outcome = summary["outcome"] + (f" ({cause})" if summary["outcome"] == "crash" else "")
    if summary["outcome"] == "crash":
        ax.plot(log["px"][-1], log["py"][-1], "X", color="red", ms=12, label=f"crash: {cause}")
        ax.annotate(cause, (log["px"][-1], log["py"][-1]), xytext=(8, 8),
                    textcoords="offset points", color="red", fontsize=9)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(f"{cfg['planner']['variant']} in {os.path.basename(cfg['world'])}: "
                 f"{outcome} after {summary['sim_time_s']:.1f} s, "
                 f"min clearance {summary['min_clearance_m']:.2f} m")
    fig.colorbar(sc, ax=ax, label="speed (m/s)", fraction=0.02)
    ax.legend(loc="upper left", fontsize=7, ncol=5)
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "run_topdown.png"), dpi=120)

    fig, (a1, a2) = plt.subplots(2, 1, figsize=(10, 6), sharex=True)
    a1.plot(log["t"], log["tracking_error_m"], lw=0.8, label="|p - p_ref|")
    if summary.get("funnel_bound_valid", True):
        a1.axhline(summary["funnel_bound_m"], color="tab:red", ls="--", label="funnel bound")
    else:
        a1.plot([], [], " ", label="funnel bound not valid (outside authority)")
    if "funnel_predicted_3sigma_m" in summary:
        a1.axhline(summary["funnel_predicted_3sigma_m"], color="tab:purple", ls=":",
                   label="predicted 3-sigma")
    a1.set_ylabel("tracking error (m)")
    a1.legend(fontsize=8)
    a2.plot(log["t"], log["clearance_m"], lw=0.8, label="vehicle centre")
    a2.plot(log["t"], log["ref_clearance_m"], lw=0.8, label="reference")
    a2.axhline(0.35, color="0.3", ls=":", label="hull radius 0.35 m (contact below)")
    a2.set_ylabel("clearance to obstacles (m)")
    a2.set_xlabel("t (s)")
    a2.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "run_tracking.png"), dpi=120)
    print(f"plots: {out_dir}/run_topdown.png {out_dir}/run_tracking.png")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: plot_run.py OUT_DIR")
    main(sys.argv[1])
