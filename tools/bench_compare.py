#!/usr/bin/python3
"""Side-by-side benchmark of two quadloop builds in one run.

Usage: tools/bench_compare.py OLD_BINARY NEW_BINARY [--rounds N] [--only sim,lidar,planner]
                              [--sim-seconds S] [--sim-set KEY=VALUE ...]
(--sim-set passes `--set KEY=VALUE` to both builds' `bench sim`, e.g. loop.planning_dim=3.)

Runs `bench sim`, `bench lidar` and `bench planner` of both binaries alternately (old, new, old,
new, ...) so that both meet the same machine load, takes the median of each figure over the
rounds, and prints old, new and new/old. Results of the planner (expanded nodes, cost) and of the
lidar (range differences) must be equal between the builds; the script says so when they are not.
Speed figures move with the machine's load: compare only figures printed by one run of this
script. Run it from the repository root (the benchmarks read config/ and worlds/).
"""
import argparse
import json
import os
import statistics
import subprocess
import sys

BENCHES = {
    "sim": ["bench", "sim", "--seconds", "20"],
    "lidar": ["bench", "lidar", "--scans", "200"],
    "planner": ["bench", "planner", "--runs", "5"],
}


def run(binary, args):
    out = subprocess.run([binary] + args, check=True, capture_output=True, text=True).stdout
    return json.loads(out)


def figures(kind, j):
    """(speed figures: name -> value, higher is better unless name ends in _ms/_us) and
    (result figures that must agree between builds)."""
    speed, result = {}, {}
    if kind == "sim":
        for part in ("physics", "physics_control", "physics_control_lidar", "full_loop"):
            speed[part + " real-time factor"] = j[part]["real_time_factor"]
            result[part + " outcome"] = j[part]["outcome"]
        for stage, sec in j.get("full_loop_stages", {}).get("seconds", {}).items():
            speed["stage " + stage + " wall s"] = sec  # lower is better
    elif kind == "lidar":
        speed["fast us/scan"] = j["fast_us_per_scan"]
        speed["mj_ray us/scan"] = j["mj_ray_us_per_scan"]
        result["max_abs_range_diff_m"] = j["max_abs_range_diff_m"]
        result["hit_mismatches"] = j["hit_mismatches"]
    elif kind == "planner":
        for c in j["cases"]:
            name = "%s %s %.1f %s %s" % (c["map"], c["control"], c["u_max"], c["collision_check"],
                                         c["heuristic"])
            speed[name + " cpu ms"] = c["median_cpu_ms"]
            result[name + " expanded/cost"] = (c["expanded"], c["cost"], c["status"])
    return speed, result


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("old")
    ap.add_argument("new")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--only", default="sim,lidar,planner")
    ap.add_argument("--sim-seconds", type=float, default=20.0)
    ap.add_argument("--sim-set", action="append", default=[])
    a = ap.parse_args()
    BENCHES["sim"] = ["bench", "sim", "--seconds", repr(a.sim_seconds)]
    for kv in a.sim_set:
        BENCHES["sim"] += ["--set", kv]
    kinds = [k for k in a.only.split(",") if k]
    for k in kinds:
        if k not in BENCHES:
            print("bench_compare: --only: %s: allowed %s" % (k, ", ".join(BENCHES)), file=sys.stderr)
            return 2
    for b in (a.old, a.new):
        if not os.access(b, os.X_OK):
            print("bench_compare: %s: not an executable" % b, file=sys.stderr)
            return 2
    print("load average at start: %.2f %.2f %.2f" % os.getloadavg())
    print("bench sim: %s" % " ".join(BENCHES["sim"]))
    mismatch = False
    for kind in kinds:
        samples = {"old": [], "new": []}
        results = {"old": None, "new": None}
        for r in range(a.rounds):
            for tag, binary in (("old", a.old), ("new", a.new)):
                print("  %s round %d/%d: %s" % (kind, r + 1, a.rounds, tag), file=sys.stderr)
                speed, result = figures(kind, run(binary, BENCHES[kind]))
                samples[tag].append(speed)
                results[tag] = result
        print("\n## bench %s (median of %d rounds, alternating builds)" % (kind, a.rounds))
        print("%-48s %12s %12s %9s" % ("figure", "old", "new", "new/old"))
        for name in samples["old"][0]:
            o = statistics.median(s[name] for s in samples["old"])
            n = statistics.median(s[name] for s in samples["new"])
            print("%-48s %12.4g %12.4g %9.3f" % (name, o, n, n / o if o else float("nan")))
        for name, v in results["old"].items():
            if results["new"].get(name) != v:
                mismatch = True
                print("RESULT DIFFERS: %s: old %s, new %s" % (name, v, results["new"].get(name)))
    print("\nload average at end: %.2f %.2f %.2f" % os.getloadavg())
    print("results equal between builds" if not mismatch else "results DIFFER between builds")
    return 1 if mismatch else 0


if __name__ == "__main__":
    sys.exit(main())
