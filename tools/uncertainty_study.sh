#!/usr/bin/env bash
# The study of issue 15 (README, "Planning with motion uncertainty"), end to end, in one command:
#
#   tools/uncertainty_study.sh [BATCH_DIR] [DOCS_DIR]
#
# 1. flies config/montecarlo_uncertainty.yaml with 2 jobs into BATCH_DIR (default
#    out/uncertainty_batch; an existing BATCH_DIR of the same sweep is resumed, so a stopped run
#    continues where it stopped), which also writes its aggregates and tools/plot_montecarlo.py's
#    plots there;
# 2. copies the aggregates and plots (not trials.jsonl, kept in BATCH_DIR) to DOCS_DIR (default
#    docs/uncertainty);
# 3. runs docs/uncertainty/gate_clearance.py (gate_clearance.png/.csv) and prints the must-show
#    figures and the primary and secondary outcomes.
# Needs the build (build/tools/quadloop) and /usr/bin/python3 with matplotlib.
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
batch=${1:-$repo/out/uncertainty_batch}
docs=${2:-$repo/docs/uncertainty}
bin="$repo/build/tools/quadloop"
[[ -x "$bin" ]] || { echo "uncertainty_study.sh: $bin not built (see README)" >&2; exit 2; }
resume=()
[[ -f "$batch/sweep.json" ]] && resume=(--resume)
"$bin" montecarlo --config "$repo/config/montecarlo_uncertainty.yaml" --jobs 2 --out "$batch" \
  "${resume[@]}"
mkdir -p "$docs"
for f in summary.json summary.csv sweep.json pairs.csv funnels.csv montecarlo_crash_rate.png \
  montecarlo_funnels.png montecarlo_paths.png; do
  [[ -f "$batch/$f" ]] && cp "$batch/$f" "$docs/$f"
done
/usr/bin/python3 "$repo/docs/uncertainty/gate_clearance.py" "$batch" "$docs"
