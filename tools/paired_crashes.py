#!/usr/bin/python3
"""Paired comparison of two planner variants of a Monte Carlo batch, per wind level.

usage: /usr/bin/python3 tools/paired_crashes.py OUT A B [--level L ...]

Reads OUT/trials.jsonl. Trial k of every cell flies the same seed (common random numbers), so
the trials of A and B pair by trial index. Prints per level: crashes of each (and by cause), the
discordant pairs (b: only A crashed, c: only B crashed), the exact two-sided sign test p value
(Binomial(b + c, 1/2)), and the median time to goal and mean speed of each over the flights that
reached the goal.

The paired crash test is also computed by every `quadloop montecarlo` run (summary.json `pairs`
and `primary`, pairs.csv: every pair of variants per level, exact McNemar p and the pairs
needed for 80 % power); this script adds the causes and the speeds.
"""
import argparse
import json
import math
import statistics
import sys


def sign_test_two_sided(b, c):
    n = b + c
    if n == 0:
        return 1.0
    k = min(b, c)
    tail = sum(math.comb(n, i) for i in range(k + 1)) / 2.0**n
    return min(1.0, 2.0 * tail)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out")
    ap.add_argument("a")
    ap.add_argument("b")
    ap.add_argument("--level", action="append")
    args = ap.parse_args()
    trials = {}
    with open(args.out + "/trials.jsonl") as f:
        for n, line in enumerate(f, 1):
            try:
                t = json.loads(line)
            except json.JSONDecodeError as e:
                sys.exit(f"{args.out}/trials.jsonl:{n}: not JSON: {e}")
            trials[(t["variant"], t["level"], t["trial"])] = t
    levels = args.level or sorted({k[1] for k in trials}, key=lambda l: [k[1] for k in trials].index(l))
    for level in levels:
        ks = sorted(k[2] for k in trials if k[0] == args.a and k[1] == level)
        pairs = [(trials[(args.a, level, k)], trials.get((args.b, level, k))) for k in ks]
        pairs = [(x, y) for x, y in pairs if y is not None]
        if not pairs:
            print(f"{level}: no paired trials of {args.a} and {args.b}")
            continue
        crash = lambda t: t["outcome"] == "crash"
        b = sum(1 for x, y in pairs if crash(x) and not crash(y))
        c = sum(1 for x, y in pairs if crash(y) and not crash(x))

        def describe(i, name):
            ts = [p[i] for p in pairs]
            causes = {}
            for t in ts:
                if crash(t):
                    causes[t.get("crash_cause", "?")] = causes.get(t.get("crash_cause", "?"), 0) + 1
            goals = [t for t in ts if t["outcome"] == "goal"]
            t_goal = statistics.median(t["sim_time_s"] for t in goals) if goals else float("nan")
            speed = statistics.mean(t["path_length_m"] / t["sim_time_s"] for t in goals) if goals else float("nan")
            by = " ".join(f"{k}={v}" for k, v in sorted(causes.items()))
            return (f"{name} {sum(1 for t in ts if crash(t))}/{len(ts)} crashes ({by or 'none'}), "
                    f"median time to goal {t_goal:.2f} s, mean speed {speed:.2f} m/s")

        print(f"{level}: {describe(0, args.a)}; {describe(1, args.b)}; discordant: only {args.a} "
              f"{b}, only {args.b} {c}, two-sided sign test p = {sign_test_two_sided(b, c):.3f}")


if __name__ == "__main__":
    main()
