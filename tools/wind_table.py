#!/usr/bin/env python3
"""Per wind level of a Monte Carlo batch: the wind, the vehicle's authority and the funnels.

Usage: python3 tools/wind_table.py OUT [--quadloop build/tools/quadloop]

For each level, `quadloop check` on the level's effective scenario (OUT/cells/V/L/scenario.yaml)
gives the mean wind at the flight altitude, the turbulence sigmas, the worst-case disturbance and
the horizontal authority margin (sim/loop/authority_report.h); OUT/summary.json gives, per planner,
the worst-case bound and whether it applies, the predicted 3-sigma radius of the tracking error
(the linearised loop driven by the turbulence, sim/loop/funnel_analysis.h), and the empirical
p99.7 and maximum of the error over all logged samples of the cell. Prints a Markdown table.
"""
import argparse
import json
import os
import subprocess
import sys


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out", help="Monte Carlo output directory")
    ap.add_argument("--quadloop", default=os.path.join(os.path.dirname(__file__), "..", "build",
                                                       "tools", "quadloop"))
    args = ap.parse_args()
    summary_path = os.path.join(args.out, "summary.json")
    try:
        with open(summary_path) as f:
            summary = json.load(f)
    except (OSError, ValueError) as e:
        sys.exit(f"wind_table: {summary_path}: {e}")
    cells = summary["cells"]
    levels = []
    for c in cells:
        if c["level"] not in levels:
            levels.append(c["level"])
    print("| level | mean m/s | sigma u/v/w m/s | w_max m/s^2 | margin m/s^2 | planner | bound m "
          "| predicted 3-sigma m | p99.7 m | max m |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for level in levels:
        first = next(c for c in cells if c["level"] == level)
        scenario = os.path.join(args.out, "cells", first["variant"], level, "scenario.yaml")
        r = subprocess.run([args.quadloop, "check", "--config", scenario], capture_output=True,
                           text=True)
        if r.returncode != 0:
            sys.exit(f"wind_table: quadloop check --config {scenario}: {r.stderr.strip()}")
        check = json.loads(r.stdout)
        w, a = check["wind"], check["authority"]
        sig = "/".join(f"{s:.2f}" for s in w["sigma_uvw_mps"])
        head = (f"| {level} | {w['mean_speed_mps']:.2f} | {sig} | "
                f"{w['disturbance_accel_max_mps2']:.2f} | {a['horizontal_margin_mps2']:+.2f} |")
        for c in (c for c in cells if c["level"] == level):
            def num(k):
                v = c.get(k)
                return "-" if v is None else f"{v:.3f}"
            bound = num("funnel_bound_m") + ("" if c.get("funnel_bound_valid") else " (not valid)")
            print(f"{head} {c['variant']} | {bound} | {num('funnel_predicted_3sigma_m')} | "
                  f"{num('tracking_p997_m')} | {num('tracking_max_m')} |")
            head = "| | | | | |"


if __name__ == "__main__":
    main()
