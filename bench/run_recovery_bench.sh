#!/usr/bin/env bash
# `lightrocks check` on the 10,000-model synthetic library with two builds, runs alternating so
# that machine load falls on both alike; prints the median wall and CPU (user + system) time of
# each and the change. On a loaded machine the CPU time is the fairer measure.
# Usage: bench/run_recovery_bench.sh BEFORE_BUILD_DIR AFTER_BUILD_DIR [RUNS]
# (e.g. a build of the commit before a change of the frontend, and one of the change).
set -euo pipefail
cd "$(dirname "$0")/.."
before="$(pwd)/$1/cli/lightrocks"
after="$(pwd)/$2/cli/lightrocks"
runs=${3:-7}
gen="$(pwd)/$2/bench/lr_gen_library"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$gen" "$work/lib" 10000 > /dev/null

timed() {  # "wall cpu" seconds of one check, run away from lightrocks.toml
  (cd "$work" && /usr/bin/time -f "%e %U %S" "$1" check "$work/lib" > /dev/null 2> "$work/time") ||
    true
  tail -1 "$work/time" | awk '{ printf "%s %.2f\n", $1, $2 + $3 }'
}
median() { sort -n | awk '{ v[NR] = $1 } END { print v[int((NR + 1) / 2)] }'; }

: > "$work/before"
: > "$work/after"
for ((i = 0; i < runs; ++i)); do
  timed "$before" >> "$work/before"
  timed "$after" >> "$work/after"
done
bw=$(cut -d' ' -f1 "$work/before" | median)
bc=$(cut -d' ' -f2 "$work/before" | median)
aw=$(cut -d' ' -f1 "$work/after" | median)
ac=$(cut -d' ' -f2 "$work/after" | median)
echo "## lightrocks check, 10,000 models, median of $runs runs ($(nproc) cores)"
echo
echo "| build | wall s | CPU s |"
echo "|---|---:|---:|"
echo "| $1 | $bw | $bc |"
echo "| $2 | $aw | $ac |"
echo
awk -v a="$aw" -v b="$bw" 'BEGIN { printf "change of wall time: %+.1f %%\n", 100 * (a - b) / b }'
awk -v a="$ac" -v b="$bc" 'BEGIN { printf "change of CPU time: %+.1f %%\n", 100 * (a - b) / b }'
