#!/usr/bin/env bash
# `lightrocks verify` on the published iiwa and Panda descriptions in ../shared/robots (10 poses,
# 20 motions per cell), and collision checks/s with and without the robots' collision filters.
# Then `lightrocks verify` and `lightrocks report` as processes on the iiwa's cell (what a user
# runs; issue 16 asks for report within 1.5 times verify), RUNS times each, alternating; and
# `lightrocks verify --jobs 1` against `--jobs 2` on the real-robot cells and the shipped and
# faulty cells (issue 16 goal 6), RUNS times each, alternating, with a check that both print
# the same bytes.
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

echo
echo "## lightrocks verify --jobs 1 and --jobs 2 as processes (wall s, CPU s; best of $runs)"
echo
echo "| cell | models | jobs 1 wall | jobs 1 CPU | jobs 2 wall | jobs 2 CPU | wall 1 / 2 | same bytes |"
echo "|---|---|---:|---:|---:|---:|---:|---|"
jobs_case() {  # NAME MODELS ARGS…
  local name=$1 models=$2
  shift 2
  local best1="" best2="" cpu1="" cpu2="" same=yes
  for run in $(seq 1 "$runs"); do
    for jobs in 1 2; do
      /usr/bin/time -o "$cells/jobs.time" -f "%e %U %S" "$build/cli/lightrocks" verify "$@" \
        --jobs "$jobs" --format json > "$cells/jobs$jobs.json" 2>/dev/null || true
      read -r wall user sys < <(tail -1 "$cells/jobs.time")
      cpu=$(awk -v u="$user" -v s="$sys" 'BEGIN { printf "%.2f", u + s }')
      if [ "$jobs" = 1 ]; then
        if [ -z "$best1" ] || awk -v a="$wall" -v b="$best1" 'BEGIN { exit !(a < b) }'; then best1=$wall; cpu1=$cpu; fi
      else
        if [ -z "$best2" ] || awk -v a="$wall" -v b="$best2" 'BEGIN { exit !(a < b) }'; then best2=$wall; cpu2=$cpu; fi
      fi
    done
    cmp -s "$cells/jobs1.json" "$cells/jobs2.json" || same=no
  done
  awk -v n="$name" -v m="$models" -v a="$best1" -v b="$cpu1" -v c="$best2" -v d="$cpu2" -v s="$same" \
    'BEGIN { printf "| %s | %s | %.2f | %.2f | %.2f | %.2f | %.2f | %s |\n", n, m, a, b, c, d, a / c, s }'
}
for bench in Bench0 Bench1 Bench2 Bench3; do
  jobs_case "$bench (real robots)" demo "${packages[@]}" --workcell "$cells/cells/$bench.workcell" \
    "$cells/models/demo" -I "$cells/models"
done
for study in ScrewCell:screwing StackCell:stacking SocketCell:sockets LightbulbCell:lightbulb ConveyorCell:conveyor; do
  jobs_case "${study%%:*}" "${study#*:}" --workcell "models/cells/${study%%:*}.workcell" "models/assembly/${study#*:}"
done
jobs_case FaultyCell Sweep.skill --workcell models/examples/faulty/cells/FaultyCell.workcell \
  models/examples/faulty/motions/Sweep.skill
jobs_case CagedCell Escape.skill --workcell models/examples/faulty/cells/CagedCell.workcell \
  models/examples/faulty/motions/Escape.skill
jobs_case ScrewCellLowBar screwing --workcell models/examples/faulty/crosslayer/cells/ScrewCellLowBar.workcell \
  models/assembly/screwing -I models
