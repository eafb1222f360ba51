#!/usr/bin/env bash
# Times `lightrocks check` on synthetic libraries and single large nets; prints tables.
# Usage: bench/run_check_bench.sh [BUILD_DIR]   (default: build)
# LR_BENCH_MODELS overrides the library sizes (default "1000 10000 50000 100000"). CPU s is
# user + system time of all threads: on a shared machine the steadier number.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
lr="$(pwd)/$build/cli/lightrocks"
gen="$(pwd)/$build/bench/lr_gen_library"
models_dir="$(pwd)/models"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

measure() {  # prints: seconds peak_MiB cpu_seconds; runs in the scratch folder, away from lightrocks.toml
  (cd "$work" && /usr/bin/time -f "%e %M %U %S" "$@" > /dev/null 2> "$work/time") || true
  tail -1 "$work/time" | awk '{ printf "%s %.0f %.2f\n", $1, $2 / 1024, $3 + $4 }'
}

echo "## lightrocks check on synthetic libraries ($(nproc) cores)"
echo
echo "| models | lines | wall s | CPU s | peak MiB | lines/s |"
echo "|---:|---:|---:|---:|---:|---:|"
for models in ${LR_BENCH_MODELS:-1000 10000 50000 100000}; do
  rm -rf "$work/lib" && "$gen" "$work/lib" "$models" > /dev/null
  lines=$(find "$work/lib" -type f -name '*.*' ! -name '.*' -exec cat {} + | wc -l)
  read -r secs mib cpu < <(measure "$lr" check "$work/lib")
  echo "| $models | $lines | $secs | $cpu | $mib | $(awk -v l="$lines" -v s="$secs" 'BEGIN { printf "%.0f", l / (s > 0 ? s : 0.001) }') |"
done
echo
echo "## lightrocks check on the shipped models"
echo
read -r secs mib cpu < <(measure "$lr" check "$models_dir")
echo "| files | wall s | peak MiB |"
echo "|---:|---:|---:|"
echo "| $(find models -name '*.*' ! -name '*.md' ! -path '*/examples/*' | wc -l) | $secs | $mib |"
echo
echo "## net analyses of a single skill"
echo
echo "| nodes | wall s | CPU s | µs per node |"
echo "|---:|---:|---:|---:|"
for nodes in 1000 10000 100000; do
  rm -rf "$work/net" && "$gen" "$work/net" 40 --net-size "$nodes" > /dev/null
  read -r secs mib cpu < <(measure "$lr" check "$work/net")
  echo "| $nodes | $secs | $cpu | $(awk -v n="$nodes" -v s="$secs" 'BEGIN { printf "%.2f", s * 1e6 / n }') |"
done
echo
echo "Per phase, CPU time included: $build/bench/lr_bench_phases --repeat 3 DIR…"
