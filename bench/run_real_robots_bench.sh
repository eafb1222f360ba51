#!/usr/bin/env bash
# `lightrocks verify` on the published iiwa and Panda descriptions in ../shared/robots (10 poses,
# 20 motions per cell), and collision checks/s with and without the robots' collision filters.
# Then `lightrocks verify` and `lightrocks report` as processes on the iiwa's cell (what a user
# runs; issue 16 asks for report within 1.5 times verify), RUNS times each, alternating.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
runs=${2:-3}
if [ ! -d ../shared/robots ]; then
  echo "no ../shared/robots next to the checkout: nothing to measure" >&2
  exit 2
fi
"$build/bench/lr_bench_real_robots" .

robots=$(cd ../shared/robots && pwd)
cells=${TMPDIR:-/tmp}/lr-bench-real-robots
packages=(--package "drake=$robots/drake" --package "wsg_50_description=$robots/wsg_50_description"
          --package "example-robot-data=$robots/example-robot-data")
cell=$cells/cells/Bench0.workcell
echo
echo "## lightrocks verify and report as processes, drake iiwa14 primitive + WSG-50 (wall s, CPU s)"
echo
echo "| run | verify wall | verify CPU | report wall | report CPU | report / verify wall (CPU) |"
echo "|---:|---:|---:|---:|---:|---:|"
for run in $(seq 1 "$runs"); do
  # %e wall, %U + %S CPU; findings exit 1, which is no failure here.
  /usr/bin/time -o "$cells/verify.time" -f "%e %U %S" "$build/cli/lightrocks" verify \
    "${packages[@]}" --workcell "$cell" "$cells/models/demo" -I "$cells/models" > /dev/null 2>&1 || true
  /usr/bin/time -o "$cells/report.time" -f "%e %U %S" "$build/cli/lightrocks" report \
    "${packages[@]}" --workcell "$cell" -I "$cells/models" "$cells/models/demo" "$cell" \
    -o "$cells/report.html" > /dev/null 2>&1 || true
  v=$(tail -1 "$cells/verify.time")
  r=$(tail -1 "$cells/report.time")
  awk -v run="$run" -v v="$v" -v r="$r" 'BEGIN {
    split(v, a, " "); split(r, b, " "); vc = a[2] + a[3]; rc = b[2] + b[3];
    printf "| %d | %.2f | %.2f | %.2f | %.2f | %.2f (%.2f) |\n", run, a[1], vc, b[1], rc, b[1] / a[1], rc / vc }'
done
