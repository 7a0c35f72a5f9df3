#!/usr/bin/env bash
# Mutation check (issue 16): applies deliberate bugs one at a time to a scratch copy of the tree,
# rebuilds, runs tests, and prints which mutants survived. A test suite that lets a listed bug
# through is missing a test. Not in CI (it rebuilds and re-runs tests once per mutant).
#
#   tools/mutation_check.sh [--scratch DIR] [--full] [--only NAME[,NAME...]] [--list]
#
#   --scratch DIR  the scratch copy (default: <repo>-mutants beside the checkout). It is synced
#                  from the checkout (tracked and untracked, not ignored, files; content compared,
#                  so only changed files are rewritten) and keeps its build directory between
#                  runs, so the first run builds everything and later ones only what changed.
#                  The checkout itself is never modified.
#   --full         for every mutant, run the whole fast suite (ctest -LE long --stop-on-failure)
#                  even when its targeted tests already killed it.
#   --only         run only the named mutants.   --list   print the mutants and exit.
#
# Per mutant: the anchor text must occur exactly once in its file (else the script stops: the
# code moved, update the mutant); the file is patched; the mutant's targeted tests are built and
# run (a failure kills it); if they all pass, everything is built and the whole fast suite runs
# (ctest -LE long --stop-on-failure; a failure kills it, else it SURVIVED). A mutant with MUST
# tests also runs each of those and reports whether each one fails on its own (the crash-detection
# mutant must be killed by the crash gate as well as by the simulator's unit test). Then the file
# is restored. The targeted tests are first run on the unmutated copy: they must pass there.
# Exit status: 0 if every mutant is killed (and every MUST test kills its mutant), 1 otherwise.
set -euo pipefail

repo=$(cd "$(dirname "$0")/.." && pwd)
scratch="$repo-mutants"
full=0
only=""
list=0
while [[ $# -gt 0 ]]; do
  case "$1" in
    --scratch) scratch="$2"; shift 2 ;;
    --full) full=1; shift ;;
    --only) only="$2"; shift 2 ;;
    --list) list=1; shift ;;
    -h|--help) sed -n '2,27p' "$0"; exit 0 ;;
    *) echo "mutation_check.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
jobs=${MUTATION_JOBS:-2}

# One mutant a line, fields separated by ' @@ ' (the anchor and replacement are taken verbatim,
# leading spaces included): name @@ file @@ anchor (exact text, found once) @@ replacement @@
# ctest -R regex of its targeted tests @@ their build targets @@ MUST test regexes (';'-separated,
# optional)
read -r -d '' MUTANTS <<'EOF' || true
crash_detection_off @@ sim/core/simulator.cc @@     if (v1 != v2) { @@     if (false && v1 != v2) { @@ ^(SimulatorTest\.DroppedOntoAnObstacle|WallContactTest\.) @@ sim_simulator_test sim_wall_contact_test sim_crash_rate_regression_test @@ ^SimulatorTest\.DroppedOntoAnObstacleIsACrashAtTheRightTime$;^CrashGate\.SevereLevelCrashesOnFreshSeeds$
funnel_ref_step_margin_removed @@ controller/funnel.cc @@ f.radius_m = f.wind_term_m + f.ref_step_term_m; @@ f.radius_m = f.wind_term_m; @@ ^FunnelTest\. @@ controller_funnel_test @@
funnel_lag_smaller_bound @@ controller/funnel.cc @@ if (!(f.radius_m <= best.radius_m)) best = f; @@ if (best.radius_m < 0.0 || f.radius_m < best.radius_m) best = f; @@ ^FunnelTest\. @@ controller_funnel_test @@
lattice_clearance_shortcut_no_cell_margin @@ planner/lattice_search.cc @@ return s.distance[idx] - s.cell_diagonal; @@ return s.distance[idx]; @@ ^(LatticeSearchOptionsTest|LatticeSearchTest|PlannerValidity)\. @@ planner_lattice_search_options_test planner_lattice_search_test planner_planner_validity_test @@
inflation_one_cell_smaller @@ planner/planning_map.cc @@ const double r_cells = robot_radius_m / res; @@ const double r_cells = robot_radius_m / res - 1.0; @@ ^(DistanceFieldTest|PlanningMapTest|PlannerValidity)\. @@ planner_distance_field_test planner_planner_validity_test @@
wilson_interval_no_denominator @@ sim/montecarlo/aggregates.cc @@ const double half = z * std::sqrt(p * (1.0 - p) / nn + z2 / (4.0 * nn * nn)) / denom; @@ const double half = z * std::sqrt(p * (1.0 - p) / nn + z2 / (4.0 * nn * nn)); @@ ^(WilsonInterval|AggregatesByHand)\. @@ sim_montecarlo_test sim_aggregates_by_hand_test @@
wind_seed_ignored @@ sim/core/simulator.cc @@ wind_ = MakeWindModel(config_.wind, DeriveSeed(config_.seed, kSeedWind), @@ wind_ = MakeWindModel(config_.wind, DeriveSeed(0, kSeedWind), @@ ^SeedStreams\. @@ sim_seed_streams_test @@
mcnemar_one_sided @@ sim/montecarlo/paired_stats.cc @@ return std::min(1.0, 2.0 * BinomialCdf(std::min(b, c), b + c, 0.5)); @@ return std::min(1.0, BinomialCdf(std::min(b, c), b + c, 0.5)); @@ ^(ExactMcNemar|PairedAggregates)\. @@ sim_paired_stats_test @@
quantile_lower_order_statistic @@ sim/montecarlo/aggregates.cc @@ return values[lo] + (h - static_cast<double>(lo)) * (values[hi] - values[lo]); @@ return values[lo]; @@ ^(Quantile|AggregatesByHand)\. @@ sim_montecarlo_test sim_aggregates_by_hand_test @@
brake_at_twice_a_max @@ sim/loop/closed_loop.cc @@ a_brake_ = config_.planner.a_max; @@ a_brake_ = 2.0 * config_.planner.a_max; @@ ^ReplanFailureTest\. @@ sim_replan_failure_test @@
keep_without_collision_check @@ sim/loop/closed_loop.cc @@   if (!CollisionFree(*cycle.latest, cycle.t_c, planning_map_)) return false; @@   if (false) return false; @@ ^ReplanFailureTest\. @@ sim_replan_failure_test @@
plan_stop_check_skipped @@ sim/loop/closed_loop.cc @@   if (usable && !planner::TrajectoryStopsInKnownFree( @@   if (false && usable && !planner::TrajectoryStopsInKnownFree( @@ ^(ReplanFailureTest|LoopOptionsFlightTest)\. @@ sim_replan_failure_test sim_loop_options_flight_test @@
lidar_seed_ignored @@ sim/loop/closed_loop.cc @@ DeriveSeed(config_.seed, kSeedLidar) @@ DeriveSeed(0, kSeedLidar) @@ ^SeedStreams\. @@ sim_seed_streams_test @@
heading_memo_ignores_yaw_rate @@ planner/heading_memo.h @@ Bits(pr.start.yaw),   Bits(pr.start.yaw_rate)}; @@ Bits(pr.start.yaw),   0}; @@ ^(HeadingMemo|YawPlanningTest)\. @@ planner_heading_memo_test planner_yaw_planning_test @@
EOF

fields() { python3 -c 'import re,sys; [print(f) for f in re.split(r" @@(?: |$)", sys.argv[1])]' "$1"; }

if [[ $list -eq 1 ]]; then
  while IFS= read -r line; do
    mapfile -t f < <(fields "$line")
    echo "${f[0]}  (${f[1]})"
  done <<<"$MUTANTS"
  exit 0
fi


sync_tree() {
  python3 - "$repo" "$scratch" <<'PY'
import filecmp, os, shutil, subprocess, sys
src, dst = sys.argv[1], sys.argv[2]
files = subprocess.run(["git", "-C", src, "ls-files", "-z", "--cached", "--others",
                        "--exclude-standard"], check=True, capture_output=True).stdout
files = [f for f in files.decode().split("\0") if f and os.path.isfile(os.path.join(src, f))]
wanted = set(files)
for f in files:
    s, d = os.path.join(src, f), os.path.join(dst, f)
    if os.path.exists(d) and filecmp.cmp(s, d, shallow=False):
        continue
    os.makedirs(os.path.dirname(d), exist_ok=True)
    shutil.copyfile(s, d)  # a new mtime: make rebuilds it
    shutil.copymode(s, d)
for root, dirs, names in os.walk(dst):
    rel = os.path.relpath(root, dst)
    if rel == "build" or rel.startswith("build" + os.sep):
        dirs[:] = []
        continue
    for n in names:
        r = os.path.normpath(os.path.join(rel, n))
        if r not in wanted:
            os.remove(os.path.join(root, n))
PY
}

# apply FILE ANCHOR REPLACEMENT: exactly one occurrence, else fail loudly.
apply() {
  python3 - "$scratch/$1" "$2" "$3" <<'PY'
import sys
path, old, new = sys.argv[1:4]
text = open(path).read()
n = text.count(old)
if n != 1:
    sys.exit(f"mutation_check.sh: anchor found {n} times in {path} (the code moved: update the "
             f"mutant):\n  {old}")
open(path, "w").write(text.replace(old, new))
PY
}

build() {  # build [targets...]
  local args=()
  for t in "$@"; do args+=(--target "$t"); done
  cmake --build "$scratch/build" -j"$jobs" "${args[@]}" >"$log_dir/build.log" 2>&1
}

# run_tests REGEX|'' LOGNAME: 0 if all pass; prints the failed tests' names into $failed.
failed=""
run_tests() {
  local regex="$1" out="$log_dir/$2.log"
  local args=(--test-dir "$scratch/build" -LE long --stop-on-failure --output-on-failure)
  [[ -n "$regex" ]] && args+=(-R "$regex")
  if ctest "${args[@]}" >"$out" 2>&1; then
    failed=""
    return 0
  fi
  failed=$(sed -n '/The following tests FAILED/,$p' "$out" | grep -oE '[0-9]+ - [^ ]+' |
           sed 's/^[0-9]* - //' | tr '\n' ' ')
  [[ -n "$failed" ]] || failed="(ctest error, see $out)"
  return 1
}

mkdir -p "$scratch"
log_dir="$scratch/build/mutation_logs"
echo "[mutation] syncing $repo -> $scratch"
sync_tree
mkdir -p "$log_dir"
if [[ ! -f "$scratch/build/CMakeCache.txt" ]]; then
  export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$(dirname "$scratch")}"
  cmake -S "$scratch" -B "$scratch/build" -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_CXX_COMPILER_LAUNCHER=ccache >"$log_dir/cmake.log" 2>&1
else
  cmake "$scratch/build" >"$log_dir/cmake.log" 2>&1  # new files (tests) since the last run
fi

results=()
status=0
declare -A baseline_ok
# The mutants come on fd 3: the builds and tests in the loop must not read (eat) its lines.
while IFS= read -r line <&3; do
  [[ -z "$line" ]] && continue
  mapfile -t f < <(fields "$line")
  name=${f[0]} file=${f[1]} anchor=${f[2]} repl=${f[3]} regex=${f[4]} targets=${f[5]} must=${f[6]:-}
  if [[ -n "$only" && ",$only," != *",$name,"* ]]; then continue; fi
  # shellcheck disable=SC2206
  tgts=($targets)
  build "${tgts[@]}" || { echo "[mutation] the unmutated copy does not build" >&2; exit 1; }
  if [[ -z "${baseline_ok[$regex]:-}" ]]; then
    echo "[mutation] $name: baseline of its targeted tests"
    if ! run_tests "$regex" "$name.baseline"; then
      echo "[mutation] $name: targeted tests fail WITHOUT the mutation: $failed" >&2
      exit 1
    fi
    baseline_ok[$regex]=1
  fi
  apply "$file" "$anchor" "$repl"
  verdict="" killers=""
  if ! build "${tgts[@]}"; then
    verdict="BUILD-ERROR"
  elif ! run_tests "$regex" "$name.targeted"; then
    verdict="killed" killers="$failed"
  fi
  if [[ -z "$verdict" || ( $full -eq 1 && "$verdict" == killed ) ]]; then
    if ! build; then
      verdict="BUILD-ERROR"
    elif ! run_tests "" "$name.fast_suite"; then
      verdict="killed" killers="${killers:+$killers+ }$failed"
    elif [[ -z "$verdict" ]]; then
      verdict="SURVIVED"
    fi
  fi
  must_report=""
  if [[ -n "$must" && "$verdict" != BUILD-ERROR ]]; then
    IFS=';' read -r -a musts <<<"$must"
    for m in "${musts[@]}"; do
      if run_tests "$m" "$name.must"; then
        must_report+=" [MISSED by $m]"
        status=1
      else
        must_report+=" [killed by $m]"
      fi
    done
  fi
  cp "$repo/$file" "$scratch/$file"  # restore
  [[ "$verdict" == killed ]] || status=1
  results+=("$(printf '%-44s %-11s %s%s' "$name" "$verdict" "$killers" "$must_report")")
  echo "[mutation] ${results[-1]}"
done 3<<<"$MUTANTS"

echo
echo "mutation check of $(git -C "$repo" rev-parse --short HEAD)$(git -C "$repo" diff --quiet || echo '+changes'), $(date -u +%Y-%m-%d):"
printf '%s\n' "${results[@]}"
survivors=$(printf '%s\n' "${results[@]}" | grep -c -E ' (SURVIVED|BUILD-ERROR) ' || true)
echo "$survivors of ${#results[@]} mutants not killed"
exit $status
