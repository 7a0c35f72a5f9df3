#!/usr/bin/env python3
"""The thesis's smoothness comparison of the search-based and the path-based pipeline
(Fig. 4.12 and 4.13), made with build/tools/quadloop:

  docs/smoothness/replan_moving.png   Fig. 4.12: one plan from a moving state (2 m/s toward the
      side, +y) around the pillar of worlds/single_obstacle.xml; per pipeline the path or
      trajectory its search found (top), then the final trajectory (bottom). `quadloop plan
      --goal-at-rest --out --out-path` on a 2-D map rasterised here from the world (0.1 m cells).
  docs/smoothness/replan_history.png  Fig. 4.13: every trajectory the re-planning queued in one
      closed-loop corridor flight (`quadloop run --plan-trajectories`), both pipelines, over the
      path flown.
  docs/smoothness/smoothness.csv      the smoothness figures (summary.json of each flight, the
      JSON of each plan; sim/loop/smoothness.h): the corridor flights, and closed-loop flights on
      single_obstacle.xml started at 2 m/s toward the side.

Usage: /usr/bin/python3 tools/smoothness_figures.py [--quadloop build/tools/quadloop]
           [--out docs/smoothness] [--work out/smoothness]
Deterministic: the flights use the scenario's seed; every command is printed before it runs.
"""
import argparse
import csv
import json
import math
import os
import shlex
import subprocess
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from world_geoms import REPO, draw_geoms, read_geoms  # noqa: E402

PIPELINES = [("search", "search-based (lattice A*)"), ("path_based", "path-based (grid A* -> min-snap)")]
# Fig. 4.12's query: from x = 3 m moving at 2 m/s toward +y, to the far side of the pillar.
OBSTACLE_WORLD = "worlds/single_obstacle.xml"
START = (3.0, 0.0)
START_V = (0.0, 2.0)
GOAL = (11.0, 0.0)
MAP_BOX = (-1.0, -6.0, 15.0, 6.0)  # x0, y0, x1, y1, m
MAP_RES = 0.1
SMOOTHNESS_KEYS = ["jerk_sq_integral_m2ps5", "accel_max_mps2", "curvature_max_per_m"]


def run(cmd):
    print("+ " + " ".join(shlex.quote(c) for c in cmd), flush=True)
    return subprocess.run(cmd, check=True, capture_output=True, text=True).stdout


def read_csv(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def last_json(text):
    return json.loads([line for line in text.splitlines() if line.startswith("{")][-1])


def write_map(path, geoms):
    """The world's footprints at the flight altitude as a benchmark-format 2-D map (a cell is
    occupied if its centre lies in a footprint; worlds/maps/README.md)."""
    x0, y0, x1, y1 = MAP_BOX
    nx, ny = int(round((x1 - x0) / MAP_RES)), int(round((y1 - y0) / MAP_RES))
    data = []
    for j in range(ny):
        for i in range(nx):
            x, y = x0 + (i + 0.5) * MAP_RES, y0 + (j + 0.5) * MAP_RES
            occ = False
            for g in geoms:
                gx, gy, _ = g["pos"]
                if g["type"] == "box":
                    c, s = math.cos(-g["yaw"]), math.sin(-g["yaw"])
                    lx, ly = c * (x - gx) - s * (y - gy), s * (x - gx) + c * (y - gy)
                    occ |= abs(lx) <= g["size"][0] and abs(ly) <= g["size"][1]
                else:
                    occ |= math.hypot(x - gx, y - gy) <= g["size"][0]
            data.append(100 if occ else 0)
    with open(path, "w") as f:
        f.write("- start: [%g, %g]\n- goal: [%g, %g]\n" % (START + GOAL))
        f.write("- origin: [%g, %g]\n- dim: [%d, %d]\n- resolution: %g\n" % (x0, y0, nx, ny, MAP_RES))
        f.write("- data: [" + ", ".join(map(str, data)) + "]\n")


def speed_line(ax, xs, ys, vs, vmax, lw=2.2):
    pts = list(zip(xs, ys))
    lc = LineCollection([[pts[i], pts[i + 1]] for i in range(len(pts) - 1)], cmap="viridis",
                        norm=plt.Normalize(0, vmax), linewidths=lw)
    lc.set_array(vs[:-1])
    ax.add_collection(lc)
    return lc


def figure_4_12(quadloop, out, work):
    geoms = read_geoms(OBSTACLE_WORLD)
    map_path = os.path.join(work, "single_obstacle_map.yaml")
    write_map(map_path, geoms)
    results = {}
    for variant, _ in PIPELINES:
        traj, path = (os.path.join(work, "plan_%s_%s.csv" % (variant, k)) for k in ("traj", "path"))
        j = last_json(run([quadloop, "plan", "--map", map_path, "--set", "planner.variant=" + variant,
                           "--set", "mission.start=[%g,%g,0]" % START,
                           "--set", "mission.goal=[%g,%g,0]" % GOAL,
                           "--set", "mission.start_velocity=[%g,%g,0]" % START_V,
                           "--goal-at-rest", "--out", traj, "--out-path", path]))
        if j["status"] != "success":
            raise SystemExit("plan %s: %s" % (variant, j["status"]))
        results[variant] = (j, read_csv(traj), read_csv(path))
    vmax = max(math.hypot(float(r["vx"]), float(r["vy"])) for _, t, _ in results.values() for r in t)
    fig, axes = plt.subplots(2, 2, figsize=(12, 6.8), sharex=True, sharey=True)
    for col, (variant, title) in enumerate(PIPELINES):
        j, traj, path = results[variant]
        xs, ys = [float(r["px"]) for r in traj], [float(r["py"]) for r in traj]
        vs = [math.hypot(float(r["vx"]), float(r["vy"])) for r in traj]
        for row in range(2):
            ax = axes[row][col]
            draw_geoms(ax, geoms)
            ax.add_patch(plt.Circle(geoms[0]["pos"][:2], geoms[0]["size"][0] + 0.4, fill=False,
                                    ls=":", ec="0.4", lw=0.8))
            ax.plot(*START, "ko", ms=5)
            ax.plot(*GOAL, "k*", ms=10)
            ax.annotate("", xy=(START[0] + START_V[0] * 0.6, START[1] + START_V[1] * 0.6), xytext=START,
                        arrowprops=dict(arrowstyle="->", color="tab:red", lw=1.8))
            ax.set_aspect("equal")
            ax.grid(alpha=0.3)
        top, bottom = axes[0][col], axes[1][col]
        if variant == "path_based":
            grid = [(float(r["x"]), float(r["y"])) for r in path if r["kind"] == "grid"]
            wps = [(float(r["x"]), float(r["y"])) for r in path if r["kind"] == "waypoint"]
            top.plot(*zip(*grid), "-", color="tab:blue", lw=1.2, label="grid A* shortest path")
            top.plot(*zip(*wps), "s--", color="tab:orange", lw=1.2, ms=4,
                     label="shortcut waypoints (fitted through)")
            top.set_title("%s: the shortest path found" % title, fontsize=10)
            bottom.plot(*zip(*wps), "s--", color="tab:orange", lw=0.8, ms=3, alpha=0.6)
        else:
            joints = [(float(r["x"]), float(r["y"])) for r in path if r["kind"] == "joint"]
            top.plot(xs, ys, "-", color="tab:blue", lw=1.5, label="trajectory found by the search")
            top.plot(*zip(*joints), ".", color="tab:blue", ms=5, label="primitive ends")
            top.set_title("%s: the trajectory found" % title, fontsize=10)
        top.legend(loc="lower left", fontsize=8)
        lc = speed_line(bottom, xs, ys, vs, vmax)
        bottom.set_title("final trajectory (%s), %.1f s:\nint |j|^2 dt = %.0f m^2/s^5,\n"
                         "max |a| = %.2f m/s^2, max curvature = %.2f /m" % (
                             "the search's own" if variant == "search"
                             else "min-snap through the waypoints", j["duration_s"],
                             j["jerk_sq_integral_m2ps5"], j["accel_max_mps2"],
                             j["curvature_max_per_m"]), fontsize=8.5)
    for ax in axes[1]:
        ax.set_xlabel("x [m]")
    for ax in axes[:, 0]:
        ax.set_ylabel("y [m]")
    axes[0][0].set_xlim(1.5, 12.5)
    axes[0][0].set_ylim(-2.0, 3.0)
    fig.colorbar(lc, ax=axes.ravel().tolist(), shrink=0.6, label="speed [m/s]")
    fig.suptitle("Re-planning from a moving state (2 m/s toward +y, red arrow) around one pillar "
                 "(dotted: inflated by planner.robot_radius 0.4 m)", fontsize=11)
    path = os.path.join(out, "replan_moving.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    print("wrote " + path)
    return {v: r[0] for v, r in results.items()}


def fly(quadloop, work, name, variant, args):
    d = os.path.join(work, "%s_%s" % (name, variant))
    run([quadloop, "run", "--set", "planner.variant=" + variant] + args +
        ["--plan-trajectories", "--out", d])
    return d, json.load(open(os.path.join(d, "summary.json")))


def figure_4_13(quadloop, out, work):
    flights = {v: fly(quadloop, work, "corridor", v, []) for v, _ in PIPELINES}
    cfg = flights["search"][1]["config"]
    geoms = read_geoms(cfg["world"])
    fig, axes = plt.subplots(2, 1, figsize=(14, 5.2), sharex=True, sharey=True)
    t_end = max(s["sim_time_s"] for _, s in flights.values())
    cmap = plt.get_cmap("plasma")
    for ax, (variant, title) in zip(axes, PIPELINES):
        d, s = flights[variant]
        draw_geoms(ax, geoms, altitude=cfg["loop"]["altitude_m"])
        rows = read_csv(os.path.join(d, "plan_trajectories.csv"))
        plans = {}
        for r in rows:
            plans.setdefault(int(r["plan"]), (r["action"], float(r["t0"]), []))[2].append(
                (float(r["px"]), float(r["py"])))
        n_replace = 0
        for action, t0, pts in plans.values():
            planned = action in ("replace", "escape")
            n_replace += planned
            ax.plot(*zip(*pts), "-" if planned else ":", lw=0.8, alpha=0.75,
                    color=cmap(0.9 * t0 / t_end) if planned else "tab:red")
        log = read_csv(os.path.join(d, "log.csv"))
        ax.plot([float(r["px"]) for r in log[::10]], [float(r["py"]) for r in log[::10]], "k-",
                lw=1.6, label="flown")
        ax.plot([], [], "-", color=cmap(0.4), label="re-plans (colour: time they take over)")
        ax.plot([], [], ":", color="tab:red", label="brake / stop after a failed plan")
        ax.set_title("%s: %d re-plans flown, %d failed; %s after %.1f s; reference int |j|^2 = "
                     "%.0f, flown %.0f m^2/s^5" % (title, n_replace, s["plan_failures"], s["outcome"],
                                                  s["sim_time_s"], s["ref_jerk_sq_integral_m2ps5"],
                                                  s["flown_jerk_sq_integral_m2ps5"]), fontsize=10)
        ax.set_aspect("equal")
        ax.set_ylabel("y [m]")
        ax.legend(loc="upper left", fontsize=8)
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel("x [m]")
    sm = plt.cm.ScalarMappable(cmap=cmap, norm=plt.Normalize(0, t_end / 0.9))
    fig.colorbar(sm, ax=axes.ravel().tolist(), shrink=0.7, label="sim time the re-plan takes over [s]")
    fig.suptitle("Re-planning history of one corridor flight (calm air, seed %d)" % cfg["seed"],
                 fontsize=11)
    path = os.path.join(out, "replan_history.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    print("wrote " + path)
    return flights


def write_table(out, plans, corridor, obstacle):
    path = os.path.join(out, "smoothness.csv")
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["case", "pipeline", "outcome", "time_s"] +
                   ["ref_" + k for k in SMOOTHNESS_KEYS] + ["flown_" + k for k in SMOOTHNESS_KEYS])
        for variant, _ in PIPELINES:
            j = plans[variant]
            w.writerow(["plan_from_moving_state", variant, j["status"], "%.2f" % j["duration_s"]] +
                       ["%.4g" % j[k] for k in SMOOTHNESS_KEYS] + [""] * 3)
        for case, flights in (("corridor_flight", corridor), ("single_obstacle_flight_2mps_side", obstacle)):
            for variant, _ in PIPELINES:
                s = flights[variant][1]
                w.writerow([case, variant, s["outcome"], "%.2f" % s["sim_time_s"]] +
                           ["%.4g" % s["ref_" + k] for k in SMOOTHNESS_KEYS] +
                           ["%.4g" % s["flown_" + k] for k in SMOOTHNESS_KEYS])
    print("wrote " + path)
    print(open(path).read())


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quadloop", default=os.path.join(REPO, "build/tools/quadloop"))
    ap.add_argument("--out", default=os.path.join(REPO, "docs/smoothness"))
    ap.add_argument("--work", default=os.path.join(REPO, "out/smoothness"))
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    os.makedirs(a.work, exist_ok=True)
    os.chdir(REPO)
    plans = figure_4_12(a.quadloop, a.out, a.work)
    corridor = figure_4_13(a.quadloop, a.out, a.work)
    obstacle = {v: fly(a.quadloop, a.work, "single_obstacle", v,
                       ["--world", OBSTACLE_WORLD, "--set", "mission.start_velocity=[0,2,0]"])
                for v, _ in PIPELINES}
    write_table(a.out, plans, corridor, obstacle)


if __name__ == "__main__":
    main()
