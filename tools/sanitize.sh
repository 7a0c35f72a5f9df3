#!/usr/bin/env bash
# Sanitizer job (CI runs it after tools/test.sh): ASan + UBSan + LeakSanitizer build
# (-DQUADLOOP_SANITIZE=ON, own build dir) of the bad-input table, the config tests and the
# `quadloop` program they run; any sanitizer report fails it. The bad-input tests run the program
# as a child process: a report there changes its exit status (ASan 1, LSan 23, UBSan 1, never
# the expected 2 or 0) and the tests also fail on "Sanitizer" / "runtime error:" in its output.
# Usage: tools/sanitize.sh [build dir, default build-sanitize]
set -euo pipefail
cd "$(dirname "$0")/.."
dir="${1:-build-sanitize}"
start=$SECONDS

# Tests that must exist, and tests run when the tree has them.
required=(sim_bad_input_test controller_controller_config_test)
optional=(sim_config_defaults_test)

# -O0 with line tables only (-g1): the fastest build that still gives file:line in reports
# (-g costs 40 % more compile time); these tests spend their time starting processes.
cmake -S . -B "$dir" -G "Unix Makefiles" -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG=-g1 \
  -DQUADLOOP_SANITIZE=ON >/dev/null
known=$(cmake --build "$dir" --target help | sed -n 's/^\.\.\. \([A-Za-z0-9_]*\).*/\1/p')
has_target() { grep -qx "$1" <<<"$known"; }
targets=()
for t in "${required[@]}"; do
  if ! has_target "$t"; then
    echo "sanitize: required test target $t is missing" >&2
    exit 1
  fi
  targets+=("$t")
done
for t in "${optional[@]}"; do
  if has_target "$t"; then targets+=("$t"); else echo "sanitize: no $t in this tree, skipped"; fi
done
echo "sanitize: building quadloop ${targets[*]}"
cmake --build "$dir" -j"$(nproc)" --target quadloop "${targets[@]}"

export ASAN_OPTIONS="detect_leaks=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
# Library leaks only (see the file): our code is never suppressed.
export LSAN_OPTIONS="suppressions=$PWD/tools/lsan.supp:print_suppressions=0"
# Tests of targets not built here are listed by ctest as <target>_NOT_BUILT: leave those out,
# and check that each target built here did list its tests.
for t in "${targets[@]}"; do
  if ctest --test-dir "$dir" -N -R "^${t}_NOT_BUILT\$" | grep -q "Total Tests: [1-9]"; then
    echo "sanitize: $t built but its tests were not discovered" >&2
    exit 1
  fi
done
ctest --test-dir "$dir" --output-on-failure -j"$(nproc)" -E '_NOT_BUILT$'
echo "sanitize: passed in $((SECONDS - start)) s"
